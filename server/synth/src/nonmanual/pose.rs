//! Bones: lengthening signs whose nonmanuals outlast their manual part (the hands hold), and
//! the pseudomorphs composed onto the spine, neck, head, eye and clavicle tracks.

use glam::{Quat, Vec3};
use signcast_avatar::nonmanuals::PSEUDOMORPH_RIGS;
use signcast_clip::{Clip, Curve};

use super::envelope::Envelope;

/// A hold inserted at the end of one sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// The sign's end on the old timeline.
    pub old_end: f32,
    /// How much later the sign starts on the new timeline (the holds before it).
    pub shift: f32,
    /// Length of the hold.
    pub extra: f32,
}

/// Re-keys every bone track for the new timeline: keys move by the holds before them, and
/// each hold keeps the pose the sign ended in.
pub fn retime(clip: &mut Clip, holds: &[Hold]) {
    // Holds come in sign order, so the ones before a time are a prefix of them: their
    // extras' running sums (added in the same order as a filtered sum) give the shift.
    let ordered = holds.windows(2).all(|w| w[0].old_end <= w[1].old_end);
    let mut prefix: Vec<f32> = Vec::with_capacity(holds.len() + 1);
    prefix.push(std::iter::empty::<f32>().sum());
    for h in holds {
        let last = prefix.last().copied().unwrap_or(0.0);
        prefix.push(last + h.extra);
    }
    let map = |t: f32| -> f32 {
        if ordered {
            let k = holds.partition_point(|h| h.old_end < t - 1e-6);
            return t + prefix.get(k).copied().unwrap_or(0.0);
        }
        t + holds
            .iter()
            .filter(|h| h.old_end < t - 1e-6)
            .map(|h| h.extra)
            .sum::<f32>()
    };
    for b in &mut clip.bones {
        if b.rotation.is_constant() {
            continue;
        }
        let c = &b.rotation;
        let mut keys: Vec<(f32, Quat)> = c
            .times()
            .iter()
            .zip(c.values())
            .map(|(&t, &q)| (map(t), q))
            .collect();
        for h in holds.iter().filter(|h| h.extra > 0.0) {
            let q = c.sample(h.old_end);
            keys.push((h.old_end + h.shift, q));
            keys.push((h.old_end + h.shift + h.extra, q));
        }
        keys.sort_by(|a, b| a.0.total_cmp(&b.0));
        keys.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-5);
        let (t, v): (Vec<f32>, Vec<Quat>) = keys.into_iter().unzip();
        if let Ok(curve) = Curve::new(t, v) {
            b.rotation = curve;
        }
    }
}

/// The clavicle's child that counter-rotates so that the arm keeps its direction when a
/// shoulder code moves the clavicle (Animgen keeps the hand in place; this keeps the arm's
/// orientation, so the hand moves only by the shoulder's small displacement).
fn compensating_child(joint: &str) -> Option<&'static str> {
    match joint {
        "LCLR" => Some("LUPA"),
        "RCLR" => Some("RUPA"),
        _ => None,
    }
}

/// Axes that the avatar crate gives only as "≈": the shoulder-forward code, measured on
/// Animgen's `HL` frames (corpus-nm `nm_sh_HL`: LCLR turns 17.19° about (0.174, 0, 0.985) for
/// 0.3). The right clavicle's local frame mirrors the left one (X and Z flip, as the other
/// clavicle codes show), hence RSF.
fn measured_axis(code: &str) -> Option<Vec3> {
    match code {
        "LSF" => Some(Vec3::new(0.174, 0.0, 0.985).normalize()),
        "RSF" => Some(Vec3::new(-0.174, 0.0, -0.985).normalize()),
        _ => None,
    }
}

/// Turns the pseudomorph envelopes into rotations of their joints (amount = radians, shared
/// among the joints as measured, §3.7), composed after each joint's own rotation.
pub fn apply_pseudomorphs(clip: &mut Clip, envs: &[&Envelope], times: &[f32]) {
    // Per joint: the (axis, share, envelopes of the code) acting on it, in rig order.
    type Parts<'a> = Vec<(Vec3, f32, Vec<&'a Envelope>)>;
    let mut joints: Vec<(&'static str, Parts<'_>)> = Vec::new();
    for rig in &PSEUDOMORPH_RIGS {
        let mine: Vec<&Envelope> = envs
            .iter()
            .copied()
            .filter(|e| e.name == rig.code)
            .collect();
        if mine.is_empty() {
            continue;
        }
        let axis = measured_axis(rig.code)
            .unwrap_or_else(|| Vec3::from_array(rig.axis).normalize_or_zero());
        for &(joint, share) in rig.joints {
            let part = (axis, share, mine.clone());
            match joints.iter_mut().find(|(j, _)| *j == joint) {
                Some((_, parts)) => parts.push(part),
                None => joints.push((joint, vec![part])),
            }
        }
    }
    for (joint, parts) in &joints {
        let compensate = compensating_child(joint);
        for b in clip.bones.iter_mut() {
            let post = b.bone == *joint;
            let pre = compensate == Some(b.bone.as_str());
            if !post && !pre {
                continue;
            }
            let old = &b.rotation;
            let mut t: Vec<f32> = times.iter().chain(old.times()).copied().collect();
            t.sort_by(f32::total_cmp);
            t.dedup_by(|a, b| (*a - *b).abs() < 1e-5);
            // Each part's amount at every key (the sum of its envelopes), and its rotation,
            // made again only where the amount changes (it holds over attacks' sustains and
            // is 0 outside the envelopes).
            let sums: Vec<Vec<f32>> = parts
                .iter()
                .map(|(_, _, es)| super::envelope_sums(es, &t))
                .collect();
            let mut last: Vec<Option<(u32, Quat)>> = vec![None; parts.len()];
            let mut delta = |i: usize| -> Quat {
                let mut q = Quat::IDENTITY;
                for (((axis, share, _), a), memo) in parts.iter().zip(&sums).zip(&mut last) {
                    let a = a.get(i).copied().unwrap_or(0.0);
                    let r = match *memo {
                        Some((bits, r)) if bits == a.to_bits() => r,
                        _ => {
                            let r = Quat::from_axis_angle(*axis, a * share);
                            *memo = Some((a.to_bits(), r));
                            r
                        }
                    };
                    q *= r;
                }
                q
            };
            let mut cursor = 0;
            let vals: Vec<Quat> = t
                .iter()
                .enumerate()
                .map(|(i, &t)| {
                    let d = delta(i);
                    let was = old.sample_from(t, &mut cursor);
                    if post {
                        (was * d).normalize()
                    } else {
                        (d.inverse() * was).normalize()
                    }
                })
                .collect();
            b.rotation = compress_quat(&t, &vals);
        }
    }
}

/// A rotation curve with keys that their neighbours interpolate closely dropped.
fn compress_quat(times: &[f32], vals: &[Quat]) -> Curve<Quat> {
    crate::keying::compress(times, vals, Quat::IDENTITY)
}

#[cfg(test)]
mod tests {
    use super::*;
    use signcast_avatar::nonmanuals::Anchor;
    use signcast_clip::{BoneTrack, SignSpan};

    fn clip() -> Clip {
        let track = |bone: &str, rotation| BoneTrack {
            bone: bone.into(),
            rest_translation: Vec3::ZERO,
            rotation,
        };
        Clip {
            bones: vec![
                track("HEAD", Curve::constant(Quat::IDENTITY)),
                track("NEC1", Curve::constant(Quat::IDENTITY)),
                track(
                    "RWRI",
                    Curve::new(
                        vec![0.0, 1.0, 2.0],
                        vec![Quat::IDENTITY, Quat::from_rotation_x(1.0), Quat::IDENTITY],
                    )
                    .unwrap(),
                ),
            ],
            morphs: Vec::new(),
            signs: vec![
                SignSpan {
                    gloss: "a".into(),
                    start: 0.0,
                    end: 1.0,
                },
                SignSpan {
                    gloss: "b".into(),
                    start: 1.0,
                    end: 2.0,
                },
            ],
            duration: 2.0,
        }
    }

    #[test]
    fn a_hold_keeps_the_end_pose_and_delays_the_rest() {
        let mut c = clip();
        retime(
            &mut c,
            &[
                Hold {
                    old_end: 1.0,
                    shift: 0.0,
                    extra: 0.5,
                },
                Hold {
                    old_end: 2.0,
                    shift: 0.5,
                    extra: 0.0,
                },
            ],
        );
        let w = &c.bones[2].rotation;
        let peak = Quat::from_rotation_x(1.0);
        assert!(w.sample(1.0).angle_between(peak) < 1e-5);
        assert!(w.sample(1.25).angle_between(peak) < 1e-5, "held");
        assert!(w.sample(1.5).angle_between(peak) < 1e-5);
        assert!(
            w.sample(2.0).angle_between(Quat::from_rotation_x(0.5)) < 1e-3,
            "then on, later"
        );
        assert!(w.sample(2.5).angle_between(Quat::IDENTITY) < 1e-5);
    }

    #[test]
    fn nod_turns_head_and_neck_by_their_shares() {
        let mut c = clip();
        let e = Envelope {
            name: "HTLF".into(),
            amount: 0.2,
            start_amount: 0.0,
            end_amount: 0.0,
            start: 0.0,
            attack: 0.5,
            sustain: 1.0,
            release: 0.2,
            anchors: (Anchor::Anchored, Anchor::Elastic),
            tail: false,
        };
        let times: Vec<f32> = (0..=20).map(|i| i as f32 * 0.1).collect();
        apply_pseudomorphs(&mut c, &[&e], &times);
        let head = c.bones[0].rotation.sample(1.0);
        let neck = c.bones[1].rotation.sample(1.0);
        // HEAD 1.1 and NEC1 -0.1 of 0.2 rad about −Y: a net nod of 0.2 rad.
        assert!((head.angle_between(Quat::IDENTITY) - 0.22).abs() < 1e-4);
        assert!((neck.angle_between(Quat::IDENTITY) - 0.02).abs() < 1e-4);
        assert!(((neck * head).angle_between(Quat::IDENTITY) - 0.2).abs() < 1e-4);
        let (axis, _) = head.to_axis_angle();
        assert!(axis.dot(Vec3::NEG_Y) > 0.999);
        assert!(
            c.bones[0]
                .rotation
                .sample(1.95)
                .angle_between(Quat::IDENTITY)
                < 1e-6
        );
        // Other bones are untouched.
        assert_eq!(c.bones[2], clip().bones[2]);
    }
}
