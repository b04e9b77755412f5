//! Keying: the hands' timelines sampled through arm IK into the clip's bone curves, with keys
//! dropped where their neighbours interpolate them closely.

use glam::Quat;
use signcast_clip::{BoneTrack, Clip, Curve};

use crate::Rig;
use crate::motion;
use crate::sequence::Timeline;
use crate::skeleton::Hand;

/// Samples both hands' timelines through IK into a clip of every skeleton bone, keyed at
/// `key_rate` keys per second (at least 25).
pub fn build_clip(rig: &Rig, tl: &Timeline, key_rate: f32) -> Clip {
    let key_rate = if key_rate.is_finite() {
        key_rate.clamp(25.0, 1000.0)
    } else {
        25.0
    };
    let sk = &rig.sk;
    let n = sk.names.len();
    let dur = tl.duration.max(0.0);
    let steps = ((dur * key_rate).ceil() as usize).max(1);
    let mut times: Vec<f32> = (0..=steps)
        .map(|i| (i as f32 / key_rate).min(dur))
        .collect();
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    let mut keys: Vec<Vec<Quat>> = vec![Vec::with_capacity(times.len()); n];
    let mut local = sk.bind.clone();
    for &t in &times {
        for hand in [Hand::Dominant, Hand::Nondominant] {
            let h = hand.index();
            let pose = motion::eval_items(&tl.hands[h], t, &rig.wait[h]);
            let arm = &sk.arms[h];
            let ap = crate::ik::solve(sk, &rig.rest, hand, pose.wrist, pose.rot);
            local[arm.upper] = ap.upper;
            local[arm.lower] = ap.lower;
            local[arm.wrist] = ap.wrist;
            for (&j, &q) in arm.fingers.iter().zip(&pose.fingers) {
                local[j] = q;
            }
        }
        for (k, q) in keys.iter_mut().zip(&local) {
            k.push(*q);
        }
    }
    let bones = (0..n)
        .map(|j| {
            let vals = std::mem::take(&mut keys[j]);
            BoneTrack {
                bone: sk.names[j].clone(),
                rest_translation: sk.offsets[j],
                rotation: compress(&times, vals, sk.bind[j]),
            }
        })
        .collect();
    Clip {
        bones,
        morphs: Vec::new(),
        signs: tl.spans.clone(),
        duration: dur,
    }
}

/// A curve through the keys, constant when nothing moves, with keys dropped where their
/// neighbours interpolate them closely (sampling stays cheap).
fn compress(times: &[f32], vals: Vec<Quat>, fallback: Quat) -> Curve<Quat> {
    let Some(&first) = vals.first() else {
        return Curve::constant(fallback);
    };
    if vals.iter().all(|q| q.dot(first).abs() > 1.0 - 1e-9) {
        return Curve::constant(first);
    }
    let mut kt = vec![times[0]];
    let mut kv = vec![vals[0]];
    for i in 1..vals.len() {
        let last = i + 1 == vals.len();
        if !last {
            let (t0, q0) = (
                *kt.last().unwrap_or(&times[0]),
                *kv.last().unwrap_or(&vals[0]),
            );
            let s = (times[i] - t0) / (times[i + 1] - t0);
            let b = if q0.dot(vals[i + 1]) < 0.0 {
                -vals[i + 1]
            } else {
                vals[i + 1]
            };
            let guess = q0.lerp(b, s).normalize();
            if guess.angle_between(vals[i]) < 2e-4 {
                continue;
            }
        }
        kt.push(times[i]);
        kv.push(vals[i]);
    }
    Curve::new(kt, kv).unwrap_or_else(|_| Curve::constant(first))
}
