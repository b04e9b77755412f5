//! Keyframed curves: the one primitive every track is made of.

use glam::{Quat, Vec3};

use crate::ClipError;

/// How a value moves between two keys.
pub trait Interpolate: Copy + PartialEq {
    /// The value a fraction `s` (0..=1) of the way from `a` to `b`.
    fn interpolate(a: Self, b: Self, s: f32) -> Self;
}

impl Interpolate for f32 {
    #[inline]
    fn interpolate(a: Self, b: Self, s: f32) -> Self {
        a + (b - a) * s
    }
}

impl Interpolate for Vec3 {
    #[inline]
    fn interpolate(a: Self, b: Self, s: f32) -> Self {
        a.lerp(b, s)
    }
}

impl Interpolate for Quat {
    /// Normalised linear interpolation on the short arc: keys are dense enough that nlerp's
    /// speed error is far below what a viewer sees, and it costs a fraction of slerp. One
    /// normalisation (glam's `Quat::lerp` checks the arc and normalises again).
    #[inline]
    fn interpolate(a: Self, b: Self, s: f32) -> Self {
        let b = if a.dot(b) < 0.0 { -b } else { b };
        (a + (b - a) * s).normalize()
    }
}

/// The value at `t` on the segment from key `(t0, a)` to key `(t1, b)` (`t0 <= t`): a key
/// exactly when the segment holds (nlerp of equal keys differs by rounding, and forward
/// sampling skips held segments) or `t` is on its first key (frames sampled at the key rate
/// read keys back).
#[inline]
fn on_segment<T: Interpolate>(t0: f32, t1: f32, a: T, b: T, t: f32) -> T {
    if a == b {
        return a;
    }
    on_moving_segment(t0, t1, a, b, t)
}

/// [`on_segment`] on a segment known not to hold (`a != b`).
#[inline]
fn on_moving_segment<T: Interpolate>(t0: f32, t1: f32, a: T, b: T, t: f32) -> T {
    if t == t0 {
        return a;
    }
    let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    T::interpolate(a, b, s)
}

/// A curve of keys at strictly increasing times (seconds), linearly interpolated and held
/// constant before the first and after the last key.
#[derive(Debug, Clone)]
pub struct Curve<T> {
    times: Vec<f32>,
    /// Key values; empty for a constant curve, whose value is `first`.
    values: Vec<T>,
    /// The first key's value, inline: a clip has many constant tracks, and they allocate
    /// nothing.
    first: T,
}

/// Equal keys (a constant curve equals a one-key curve at 0 with the same value).
impl<T: Interpolate + PartialEq> PartialEq for Curve<T> {
    fn eq(&self, other: &Self) -> bool {
        self.times() == other.times() && self.values() == other.values()
    }
}

impl<T: Interpolate> Curve<T> {
    /// A curve with one value for all time.
    pub fn constant(value: T) -> Self {
        // No key times or values stored (a clip has many constant tracks; an empty Vec does
        // not allocate): `times()` reads as the single key at 0, `values()` as `first`.
        Self {
            times: Vec::new(),
            values: Vec::new(),
            first: value,
        }
    }

    /// A curve through the given keys. Times must be finite and strictly increasing, and there
    /// must be as many values as times, at least one.
    // Inlined into the curve makers: a call's fixed cost was most of its price for the dozen
    // keys of a typical moving curve, and the maker's own key count folds into the checks.
    #[inline]
    pub fn new(times: Vec<f32>, values: Vec<T>) -> Result<Self, ClipError> {
        if times.is_empty() || times.len() != values.len() {
            return Err(ClipError::KeyCount {
                times: times.len(),
                values: values.len(),
            });
        }
        // Every pair compared, with no stop at the first out of order (curves are made of
        // keys in order, and the loop then runs without a branch a key), the wrong one looked
        // for only then.
        let pairs = || times.iter().zip(&times[1..]);
        if !pairs().fold(true, |ok, (a, b)| ok & (a < b)) {
            let i = pairs().position(|(a, b)| a.partial_cmp(b) != Some(std::cmp::Ordering::Less));
            return Err(ClipError::KeyOrder {
                index: i.map_or(0, |i| i + 1),
            });
        }
        // Strictly increasing times can only be infinite at the ends (a NaN or an infinity
        // inside breaks the order): the first non-finite key is the first or the last.
        let n = times.len();
        if let Some(index) = [0, n - 1].into_iter().find(|&i| !times[i].is_finite()) {
            return Err(ClipError::KeyOrder { index });
        }
        let first = values[0];
        Ok(Self {
            times,
            values,
            first,
        })
    }

    /// Key times in seconds.
    pub fn times(&self) -> &[f32] {
        if self.times.is_empty() {
            &[0.0]
        } else {
            &self.times
        }
    }

    /// Key values, one per time.
    pub fn values(&self) -> &[T] {
        if self.values.is_empty() {
            std::slice::from_ref(&self.first)
        } else {
            &self.values
        }
    }

    /// Appends a key after the last one (a track lengthened at its end keeps its keys, with no
    /// copy of them). Fails, changing nothing, unless `t` is finite and later than the last.
    pub fn push(&mut self, t: f32, value: T) -> Result<(), ClipError> {
        let n = self.times().len();
        if !(t.is_finite() && self.times().last().is_none_or(|&last| t > last)) {
            return Err(ClipError::KeyOrder { index: n });
        }
        if self.times.is_empty() {
            // A constant curve reads as one key at 0: stored as one before the second.
            self.times.push(0.0);
            self.values.push(self.first);
        }
        self.times.push(t);
        self.values.push(value);
        Ok(())
    }

    /// True when the curve has a single key (it never changes).
    pub fn is_constant(&self) -> bool {
        self.times.len() <= 1
    }

    /// The value of a curve with a single key, at every time; `None` for more keys.
    pub(crate) fn constant_value(&self) -> Option<T> {
        self.is_constant().then_some(self.first)
    }

    /// The value at time `t` (seconds).
    pub fn sample(&self, t: f32) -> T {
        // partition_point: index of the first key after t.
        let next = self.times.partition_point(|&k| k <= t);
        self.between(next, t)
    }

    /// A [`Playhead`] at `t` and the value there: for sampling forward at times that do not
    /// decrease, each step a comparison while the curve holds, a key read back where a time
    /// lands on one.
    pub fn playhead(&self, t: f32) -> (Playhead<'_, T>, T) {
        Playhead::new(self, t, 0)
    }

    /// The value at time `t`, starting the key search at `cursor` and leaving it there for the
    /// next call. Sampling forward in time this is O(1) per call.
    #[inline]
    pub fn sample_from(&self, t: f32, cursor: &mut usize) -> T {
        let n = self.times.len();
        if n <= 1 {
            return self.first;
        }
        let mut next = (*cursor).min(n);
        if next > 0 && self.times[next - 1] > t {
            // Went backwards: search again.
            next = self.times.partition_point(|&k| k <= t);
        } else {
            while next < n && self.times[next] <= t {
                next += 1;
            }
        }
        *cursor = next;
        self.between(next, t)
    }

    #[inline]
    fn between(&self, next: usize, t: f32) -> T {
        if next == 0 {
            return self.first;
        }
        if next >= self.times.len() {
            return self.values().last().copied().unwrap_or(self.first);
        }
        on_segment(
            self.times[next - 1],
            self.times[next],
            self.values[next - 1],
            self.values[next],
            t,
        )
    }

    /// Time of the last key.
    pub fn end(&self) -> f32 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

/// Forward sampling of one curve with its current segment at hand (the keys' times around the
/// time and whether the segment holds still). Clips hold most bones still most of the time and
/// key moving ones at the frame rate, so stepping a frame forward mostly costs a comparison
/// or reads a key back.
#[derive(Debug, Clone, Copy)]
pub struct Playhead<'a, T> {
    /// The curve's keys, as many times as values (at most `u32::MAX`).
    times: &'a [f32],
    values: &'a [T],
    /// The value at `until` (the last key's after it), at hand: a step onto that key reads
    /// it here, with no index into `values` to check.
    b: T,
    /// Index of the first key after the current time (u32, as `track`: with them the playhead
    /// of a rotation takes 64 bytes rather than 80).
    next: u32,
    /// That key's time (+∞ after the last key). The segment's start is read from `times` when
    /// it interpolates, not kept: a step onto a key then writes one time less.
    until: f32,
    /// The segment is known to hold (its keys are equal): set by the first step inside it, not
    /// by the step onto its first key (most of those go on to the next key at once).
    held: bool,
    /// The index of the track it samples, for the caller (a clip has far fewer than 2^32).
    pub(crate) track: u32,
}

impl<'a, T: Interpolate> Playhead<'a, T> {
    /// A playhead for track `track` at `t`, and the value there ([`Curve::sample`]'s).
    pub(crate) fn new(curve: &'a Curve<T>, t: f32, track: u32) -> (Self, T) {
        let (times, values) = (curve.times(), curve.values());
        let n = times.len().min(values.len()).min(u32::MAX as usize);
        let mut head = Self {
            times: &times[..n],
            values: &values[..n],
            b: curve.first,
            next: 0,
            until: f32::NEG_INFINITY,
            held: true,
            track,
        };
        let v = head.enter(t);
        (head, v)
    }

    /// The value at `t` (not before the previous time), or `None` when it is the previous
    /// call's: `t` still inside the same held segment.
    #[inline]
    pub fn step(&mut self, t: f32) -> Option<T> {
        if t < self.until {
            if self.held {
                return None;
            }
            let i = self.next as usize - 1;
            let a = self.values[i];
            if a == self.b {
                // The step onto the key gave its value.
                self.held = true;
                return None;
            }
            return Some(on_moving_segment(self.times[i], self.until, a, self.b, t));
        }
        // Frames at the key rate land on the next key: one segment on, its first key read
        // back (what `enter` finds, without the search). `t` is not below `until` here, so
        // `<=` tests for equality (one branch, `==` takes two for NaN).
        let next = self.next as usize + 1;
        if t <= self.until
            && let (Some(&until), Some(&b)) = (self.times.get(next), self.values.get(next))
        {
            let a = self.b;
            self.next = next as u32;
            self.until = until;
            self.b = b;
            self.held = false;
            return Some(a);
        }
        Some(self.enter(t))
    }

    /// Moves to the segment holding `t` and gives the value there.
    fn enter(&mut self, t: f32) -> T {
        let (times, values) = (self.times, self.values);
        let n = times.len().min(values.len());
        let mut next = self.next as usize;
        while next < n && times[next] <= t {
            next += 1;
        }
        // `next <= n <= u32::MAX`.
        self.next = next as u32;
        if next == 0 || n <= 1 {
            self.until = if n <= 1 { f32::INFINITY } else { times[0] };
            self.held = true;
            self.b = values[0];
            return values[0];
        }
        if next >= n {
            self.until = f32::INFINITY;
            self.held = true;
            self.b = values[n - 1];
            return values[n - 1];
        }
        self.until = times[next];
        self.b = values[next];
        let a = values[next - 1];
        self.held = a == self.b;
        if self.held {
            return a;
        }
        on_moving_segment(times[next - 1], self.until, a, self.b, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_between_keys_and_held_outside() {
        let c = Curve::new(vec![1.0, 2.0, 4.0], vec![0.0_f32, 10.0, 0.0]).unwrap();
        assert_eq!(c.sample(0.0), 0.0);
        assert_eq!(c.sample(1.5), 5.0);
        assert_eq!(c.sample(3.0), 5.0);
        assert_eq!(c.sample(9.0), 0.0);
    }

    #[test]
    fn push_appends_later_keys_only() {
        let mut c = Curve::new(vec![1.0, 2.0], vec![3.0_f32, 4.0]).unwrap();
        c.push(2.5, 5.0).unwrap();
        assert_eq!(
            c,
            Curve::new(vec![1.0, 2.0, 2.5], vec![3.0, 4.0, 5.0]).unwrap()
        );
        for t in [2.5, 1.0, f32::NAN, f32::INFINITY] {
            assert!(c.push(t, 6.0).is_err());
        }
        assert_eq!(c.times(), &[1.0, 2.0, 2.5]);
        let mut k = Curve::constant(5.0_f32);
        k.push(1.0, 6.0).unwrap();
        assert_eq!(k, Curve::new(vec![0.0, 1.0], vec![5.0, 6.0]).unwrap());
        assert_eq!(k.sample(0.5), 5.5);
    }

    #[test]
    fn cursor_sampling_matches_search_forwards_and_backwards() {
        let times: Vec<f32> = (0..50).map(|i| i as f32 * 0.1).collect();
        let values: Vec<f32> = (0..50).map(|i| ((i * 7) % 11) as f32).collect();
        let c = Curve::new(times, values).unwrap();
        let mut cursor = 0;
        for i in 0..200 {
            let t = i as f32 * 0.027;
            assert_eq!(c.sample_from(t, &mut cursor), c.sample(t), "t={t}");
        }
        assert_eq!(c.sample_from(0.05, &mut cursor), c.sample(0.05));
    }

    #[test]
    fn playhead_skips_only_values_that_cannot_have_changed() {
        // Held before 1, rising 1..2, held 2..3 (equal keys), falling 3..4, held after.
        let c = Curve::new(vec![1.0, 2.0, 3.0, 4.0], vec![0.0_f32, 1.0, 1.0, 0.5]).unwrap();
        let (mut head, mut last) = Playhead::new(&c, 0.0, 0);
        assert_eq!(last, c.sample(0.0));
        let mut skipped = Vec::new();
        for i in 1..=50 {
            let t = i as f32 * 0.1;
            match head.step(t) {
                Some(v) => last = v,
                None => skipped.push(i),
            }
            assert_eq!(last, c.sample(t), "t={t}");
        }
        // Skipped: before the first key, inside the held segment, after the last key; never
        // on the ramps.
        assert!(skipped.contains(&5) && skipped.contains(&25) && skipped.contains(&45));
        assert!(
            !skipped
                .iter()
                .any(|&i| (11..20).contains(&i) || (31..40).contains(&i))
        );
        // Quaternions: the same values as random access, through a hemisphere flip.
        let q = Curve::new(
            vec![0.0, 1.0, 2.0],
            vec![
                Quat::from_rotation_z(0.1),
                -Quat::from_rotation_z(0.5),
                Quat::from_rotation_x(0.4),
            ],
        )
        .unwrap();
        let (mut head, first) = Playhead::new(&q, 0.0, 0);
        assert_eq!(first, q.sample(0.0));
        for i in 1..=24 {
            let t = i as f32 * 0.08;
            let v = head.step(t).expect("a moving curve changes every step");
            assert_eq!(v, q.sample(t), "t={t}");
        }
        assert_eq!(head.step(2.0), Some(q.sample(2.0)), "the last key");
        assert_eq!(head.step(2.5), None, "held after the last key");
    }

    /// Keys at the frame rate, sampled at that rate: every step lands on a key (the short
    /// way on) and reads it back exactly, held runs included, as random access does.
    #[test]
    fn playhead_on_every_key_reads_the_keys_back() {
        let times: Vec<f32> = (0..40).map(|i| i as f32 / 25.0).collect();
        let values: Vec<Quat> = (0..40)
            .map(|i| Quat::from_rotation_y(((i / 3) % 5) as f32 * 0.3))
            .collect();
        let c = Curve::new(times.clone(), values.clone()).unwrap();
        let (mut head, mut last) = Playhead::new(&c, 0.0, 0);
        assert_eq!(last, values[0]);
        for (i, (&t, &key)) in times.iter().zip(&values).enumerate().skip(1) {
            if let Some(v) = head.step(t) {
                last = v;
            }
            assert_eq!(last, key, "frame {i}");
            assert_eq!(last, c.sample(t), "frame {i}");
        }
        assert_eq!(head.step(2.0), None, "held after the last key");
    }

    #[test]
    fn rejects_unordered_and_mismatched_keys() {
        assert!(matches!(
            Curve::new(vec![0.0, 0.0], vec![1.0_f32, 2.0]),
            Err(ClipError::KeyOrder { index: 1 })
        ));
        assert!(matches!(
            Curve::new(vec![0.0, f32::NAN], vec![1.0_f32, 2.0]),
            Err(ClipError::KeyOrder { .. })
        ));
        assert!(Curve::<f32>::new(vec![], vec![]).is_err());
        assert!(Curve::new(vec![0.0], vec![1.0_f32, 2.0]).is_err());
        // Infinite key times, in order or not, at the ends or inside.
        let inf = f32::INFINITY;
        for (times, index) in [
            (vec![-inf, 0.0, 1.0], 0),
            (vec![0.0, 1.0, inf], 2),
            (vec![inf], 0),
            (vec![0.0, inf, 2.0], 2),
            (vec![-inf, inf], 0),
        ] {
            let values = vec![0.0_f32; times.len()];
            assert_eq!(
                Curve::new(times.clone(), values).err(),
                Some(ClipError::KeyOrder { index }),
                "{times:?}"
            );
        }
    }

    #[test]
    fn quaternions_take_the_short_arc_and_stay_unit() {
        let a = Quat::from_rotation_z(0.1);
        let b = -Quat::from_rotation_z(0.3); // same rotation, other hemisphere
        let c = Curve::new(vec![0.0, 1.0], vec![a, b]).unwrap();
        let mid = c.sample(0.5);
        assert!((mid.length() - 1.0).abs() < 1e-5);
        assert!(mid.angle_between(Quat::from_rotation_z(0.2)) < 1e-3);
    }
}
