//! "smallest-three-16": a unit quaternion in 50 bits (one `fixed64` on the wire).
//!
//! The largest-magnitude component is dropped (its index kept in 2 bits) and rebuilt from the
//! other three, which all lie in [-1/√2, 1/√2] and are quantized to 16 bits each. The sign is
//! chosen so that the dropped component is positive (q and -q are the same rotation).

/// Name of this encoding in `StreamHeader.rotation_encoding`.
pub const ENCODING: &str = "smallest-three-16";

/// Upper bound of the angle (radians) between a rotation and its decoded encoding.
/// Per-component quantization error is at most 1/√2 / 65534 ≈ 1.08e-5; the rebuilt component
/// adds at most three times that, so the angle stays below about 7.5e-5 rad.
pub const MAX_ANGLE_ERROR: f64 = 1e-4;

// An even scale so that 0 is exactly representable (the identity round-trips exactly).
const SCALE: f32 = 65534.0;
const INV_SQRT2: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// Pack a quaternion `[x, y, z, w]`. It need not be exactly unit (it is normalised first); a
/// zero or non-finite quaternion encodes the identity.
pub fn encode(q: [f32; 4]) -> u64 {
    let len = q.iter().map(|v| v * v).sum::<f32>().sqrt();
    if !(len.is_finite() && len > 0.0) {
        return encode([0.0, 0.0, 0.0, 1.0]);
    }
    let q = q.map(|v| v / len);
    let mut largest = 0;
    for i in 1..4 {
        if q[i].abs() > q[largest].abs() {
            largest = i;
        }
    }
    let sign = if q[largest] < 0.0 { -1.0 } else { 1.0 };
    let mut packed = (largest as u64) << 48;
    let mut shift = 0;
    for (i, &v) in q.iter().enumerate() {
        if i == largest {
            continue;
        }
        let unit = ((v * sign / INV_SQRT2).clamp(-1.0, 1.0) + 1.0) * 0.5;
        packed |= ((unit * SCALE).round() as u64 & 0xffff) << shift;
        shift += 16;
    }
    packed
}

/// Unpack a quaternion `[x, y, z, w]` (unit length). Bits above 50 are ignored.
pub fn decode(packed: u64) -> [f32; 4] {
    let largest = ((packed >> 48) & 3) as usize;
    let mut q = [0.0f32; 4];
    let mut shift = 0;
    let mut sum = 0.0;
    for (i, slot) in q.iter_mut().enumerate() {
        if i == largest {
            continue;
        }
        let raw = ((packed >> shift) & 0xffff) as f32;
        let v = (raw / SCALE * 2.0 - 1.0) * INV_SQRT2;
        *slot = v;
        sum += v * v;
        shift += 16;
    }
    if let Some(slot) = q.get_mut(largest) {
        *slot = (1.0 - sum).max(0.0).sqrt();
    }
    let len = q.iter().map(|v| v * v).sum::<f32>().sqrt();
    q.map(|v| v / len)
}

/// Angle (radians) between two rotations given as quaternions `[x, y, z, w]`, computed in f64.
pub fn angle_between(a: [f32; 4], b: [f32; 4]) -> f64 {
    let norm = |q: [f32; 4]| {
        q.iter()
            .map(|&v| f64::from(v) * f64::from(v))
            .sum::<f64>()
            .sqrt()
    };
    let dot: f64 = a
        .iter()
        .zip(&b)
        .map(|(&x, &y)| f64::from(x) * f64::from(y))
        .sum();
    let c = (dot.abs() / (norm(a) * norm(b))).min(1.0);
    // 2·atan2(|sin|, |cos|) stays accurate near zero, where acos does not.
    2.0 * (1.0 - c * c).max(0.0).sqrt().atan2(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift) so the test covers many rotations without a
    /// random-number crate.
    fn quats(n: usize) -> impl Iterator<Item = [f32; 4]> {
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..n).map(move |_| {
            let q = [next(), next(), next(), next()];
            let l = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            q.map(|v| (v / l) as f32)
        })
    }

    #[test]
    fn error_stays_within_the_stated_bound() {
        let mut worst = 0.0f64;
        let special = [
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0, 0.0],
            [INV_SQRT2, INV_SQRT2, 0.0, 0.0],
            [0.5, -0.5, 0.5, -0.5],
            [-INV_SQRT2, 0.0, 0.0, INV_SQRT2],
        ];
        for q in special.into_iter().chain(quats(200_000)) {
            let packed = encode(q);
            assert!(packed < 1 << 50, "{q:?} packs into {packed:#x}");
            let back = decode(packed);
            let len: f32 = back.iter().map(|v| v * v).sum();
            assert!((len - 1.0).abs() < 1e-5);
            worst = worst.max(angle_between(q, back));
        }
        assert!(worst < MAX_ANGLE_ERROR, "worst error {worst} rad");
        // The bound is not loose by orders of magnitude: quantization really costs something.
        assert!(worst > MAX_ANGLE_ERROR / 20.0, "worst error {worst} rad");
    }

    #[test]
    fn opposite_quaternions_encode_alike() {
        for q in quats(1000) {
            assert_eq!(encode(q), encode(q.map(|v| -v)));
        }
    }

    #[test]
    fn degenerate_input_is_the_identity() {
        let id = decode(encode([0.0, 0.0, 0.0, 1.0]));
        for bad in [
            [0.0; 4],
            [f32::NAN, 0.0, 0.0, 1.0],
            [f32::INFINITY, 0.0, 0.0, 0.0],
        ] {
            assert_eq!(decode(encode(bad)), id);
        }
        assert!(angle_between(id, [0.0, 0.0, 0.0, 1.0]) < 1e-6);
    }

    #[test]
    fn angle_between_measures_rotation_angles() {
        let half = 0.3f32;
        let q = [half.sin(), 0.0, 0.0, half.cos()];
        assert!((angle_between([0.0, 0.0, 0.0, 1.0], q) - 0.6).abs() < 1e-6);
    }
}
