//! Hand orientation: extended finger direction and palm orientation into the world rotation
//! of the hand (wrist frame).
//!
//! Directions are the signer's (DESIGN.md): l = +X, r = −X, u = +Y, d = −Y, o = +Z, i = −Z,
//! written for the dominant (right) hand; the other hand mirrors them when the sign is
//! left/right symmetric. The palm compass is defined for fingers pointing out (o): palm u faces
//! up, l faces left. For any other finger direction it is carried along by the shortest rotation
//! from o to that direction — this reproduces Animgen's frames on the corpus (fingers up, palm u
//! = palm towards the body; fingers left, palm l = palm towards the body).

use glam::{Mat3, Quat, Vec3};

/// The unit vector of a direction code made of the letters u d l r o i (several letters add
/// up: `ol` is out-left, the wait gesture's `ddool` is mostly down and out). `None` for an
/// empty or unknown code.
pub fn direction(code: &str) -> Option<Vec3> {
    let mut v = Vec3::ZERO;
    for c in code.chars() {
        v += match c {
            'u' => Vec3::Y,
            'd' => Vec3::NEG_Y,
            'l' => Vec3::X,
            'r' => Vec3::NEG_X,
            'o' => Vec3::Z,
            'i' => Vec3::NEG_Z,
            _ => return None,
        };
    }
    let n = v.normalize_or_zero();
    (n != Vec3::ZERO).then_some(n)
}

/// Mirror a direction in the body's mid plane (left/right symmetry).
pub fn mirror(v: Vec3) -> Vec3 {
    Vec3::new(-v.x, v.y, v.z)
}

/// The rotation that carries the reference finger direction (out, +Z) to `finger`; when the
/// fingers point straight in, it turns about the vertical so that up stays up.
pub fn compass(finger: Vec3) -> Quat {
    let f = finger.normalize_or_zero();
    if f == Vec3::ZERO {
        return Quat::IDENTITY;
    }
    if f.dot(Vec3::Z) < -0.9999 {
        return Quat::from_rotation_y(std::f32::consts::PI);
    }
    Quat::from_rotation_arc(Vec3::Z, f)
}

/// The compass of the palm for a finger direction: as [`compass`], except that a direction
/// between vertical and sideways (`ul`, `dr`, …) tilts the sideways direction's compass up or
/// down (measured: Animgen's palm for `extfidir="ul" palmor="d"` faces down-left, square to
/// the fingers in the body's plane as for `l`; the shortest rotation from out would turn it
/// 45° about the fingers).
fn palm_compass(finger: Vec3) -> Quat {
    let f = finger.normalize_or_zero();
    if f.z.abs() < 1e-4 && f.y.abs() > 1e-3 && f.x.abs() > 1e-3 {
        let sideways = Vec3::new(f.x.signum(), 0.0, 0.0);
        return Quat::from_rotation_arc(sideways, f) * compass(sideways);
    }
    if f.z < -1e-3 && f.z > -0.9999 {
        // Directions pointing in (`ui`, `di`, …) tilt the compass of `i` (measured: the palm
        // of `extfidir="ui" palmor="u"` faces up and out; the shortest rotation from out
        // would flip it).
        return Quat::from_rotation_arc(Vec3::NEG_Z, f) * compass(Vec3::NEG_Z);
    }
    compass(f)
}

/// The world direction the palm faces, for a finger direction and a palm code given in the
/// out-pointing compass (see the module comment). The result is orthogonal to `finger`.
pub fn palm_direction(finger: Vec3, palm_code_vec: Vec3) -> Vec3 {
    let p = palm_compass(finger) * palm_code_vec;
    let f = finger.normalize_or_zero();
    let p = (p - f * p.dot(f)).normalize_or_zero();
    if p == Vec3::ZERO {
        any_orthogonal(f)
    } else {
        p
    }
}

fn any_orthogonal(f: Vec3) -> Vec3 {
    let t = if f.y.abs() < 0.9 {
        Vec3::NEG_Y
    } else {
        Vec3::NEG_Z
    };
    (t - f * t.dot(f)).normalize_or_zero()
}

/// World rotation of a hand whose bone axis is local +X and whose palm normal is `palm_local`
/// (orthogonal to X), so that the fingers point along `finger` and the palm faces `palm`.
pub fn hand_rotation(finger: Vec3, palm: Vec3, palm_local: Vec3) -> Quat {
    let f = finger.normalize_or_zero();
    let f = if f == Vec3::ZERO { Vec3::Z } else { f };
    let p = palm - f * palm.dot(f);
    let p = if p.length() < 1e-5 {
        any_orthogonal(f)
    } else {
        p.normalize()
    };
    let world = Mat3::from_cols(f, p, f.cross(p));
    let pl = palm_local - Vec3::X * palm_local.x;
    let pl = if pl.length() < 1e-5 {
        Vec3::NEG_Y
    } else {
        pl.normalize()
    };
    let local = Mat3::from_cols(Vec3::X, pl, Vec3::X.cross(pl));
    Quat::from_mat3(&(world * local.transpose())).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    #[test]
    fn letters_add_up_to_unit_directions() {
        assert!(close(direction("l").unwrap(), Vec3::X));
        let ol = direction("ol").unwrap();
        assert!(close(ol, Vec3::new(1.0, 0.0, 1.0).normalize()));
        assert!(direction("").is_none());
        assert!(direction("q").is_none());
        assert!(direction("ud").is_none());
    }

    #[test]
    fn palm_compass_matches_animgen_conventions() {
        // Fingers out: palm codes are literal.
        assert!(close(palm_direction(Vec3::Z, Vec3::X), Vec3::X));
        // Fingers up: palm "up" faces the body, "down" faces away.
        assert!(close(palm_direction(Vec3::Y, Vec3::Y), Vec3::NEG_Z));
        assert!(close(palm_direction(Vec3::Y, Vec3::NEG_Y), Vec3::Z));
        // Fingers left: palm "left" faces the body.
        assert!(close(palm_direction(Vec3::X, Vec3::X), Vec3::NEG_Z));
        // Fingers in: up stays up.
        assert!(close(palm_direction(Vec3::NEG_Z, Vec3::Y), Vec3::Y));
    }

    #[test]
    fn diagonal_and_inward_fingers_keep_animgens_palm_frames() {
        let ul = direction("ul").unwrap();
        let d = direction("d").unwrap();
        // Up-left fingers, palm "down": square to the fingers in the body's plane.
        let p = palm_direction(ul, d);
        assert!(close(p, Vec3::new(1.0, -1.0, 0.0).normalize()), "{p}");
        // Up-in fingers, palm "up": up and away from the body.
        let ui = direction("ui").unwrap();
        let p = palm_direction(ui, direction("u").unwrap());
        assert!(close(p, Vec3::new(0.0, 1.0, 1.0).normalize()), "{p}");
        // Other directions are unchanged: fingers up, palm up faces the body.
        assert!(close(palm_direction(Vec3::Y, Vec3::Y), Vec3::NEG_Z));
    }

    #[test]
    fn hand_rotation_points_bone_axis_and_palm() {
        let palm_local = Vec3::new(0.0, -0.6, 0.8);
        for (f, p) in [
            (Vec3::Y, Vec3::X),
            (Vec3::NEG_Z, Vec3::Y),
            (Vec3::new(1.0, 1.0, 0.0).normalize(), Vec3::Z),
        ] {
            let q = hand_rotation(f, p, palm_local);
            assert!(close(q * Vec3::X, f));
            assert!(close(q * palm_local.normalize(), p));
        }
    }
}
