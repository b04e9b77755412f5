//! The Clip: what synthesis produces and every output consumes.
//!
//! A clip holds one rotation curve per avatar bone (in the avatar's skeleton order), one weight
//! curve per morph, and the time span of each sign. It can be sampled at any time and walked
//! at any frame rate; [`cas`] writes it in Animgen's CAS JSON form.
//!
//! ```
//! use glam::{Quat, Vec3};
//! use signcast_clip::{BoneTrack, Clip, Curve, MorphTrack, SignSpan};
//!
//! let clip = Clip {
//!     bones: vec![BoneTrack {
//!         bone: "RWRI".into(),
//!         rest_translation: Vec3::new(0.0, 0.25, 0.0),
//!         rotation: Curve::new(vec![0.0, 1.0], vec![Quat::IDENTITY, Quat::from_rotation_x(1.0)])
//!             .unwrap(),
//!     }],
//!     morphs: vec![MorphTrack { morph: "aaa".into(), weight: Curve::constant(0.5) }],
//!     signs: vec![SignSpan { gloss: "hello".into(), start: 0.0, end: 1.0 }],
//!     duration: 1.0,
//! };
//! let frames: Vec<_> = clip.frames(25.0).collect();
//! assert_eq!(frames.len(), 25);
//! assert!((frames[12].pose.rotations[0].angle_between(Quat::from_rotation_x(0.48))) < 1e-3);
//! ```

pub mod cas;
mod curve;

pub use curve::{Curve, Interpolate, Playhead};
use glam::{Quat, Vec3};
/// Track names: a bone's four-character code or a morph's name, held inline (up to 23 bytes).
pub use smol_str::SmolStr;

/// Errors in building a clip from keys.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ClipError {
    #[error(
        "a curve needs as many key values as key times, at least one (got {times} times, {values} values)"
    )]
    KeyCount { times: usize, values: usize },
    #[error("curve key {index}: key times must be finite and strictly increasing")]
    KeyOrder { index: usize },
    #[error("frame rate must be positive and finite, got {0}")]
    FrameRate(f32),
}

/// The rotation of one bone over time.
#[derive(Debug, Clone, PartialEq)]
pub struct BoneTrack {
    /// The bone's four-character name. Inline, not an `Arc<str>`: every clip names every bone,
    /// and a shared name's reference count is an atomic increment and decrement for each track
    /// of each clip (about 5 ns each here: 1.56 M of them in the synth bench's part b).
    pub bone: SmolStr,
    /// The constant offset of the bone from its parent, metres (CAS `trans`).
    pub rest_translation: Vec3,
    /// The full local rotation of the bone (not relative to rest).
    pub rotation: Curve<Quat>,
}

/// The weight of one morph target over time.
#[derive(Debug, Clone, PartialEq)]
pub struct MorphTrack {
    /// The morph's name as the avatar gives it (inline, like [`BoneTrack::bone`]).
    pub morph: SmolStr,
    pub weight: Curve<f32>,
}

/// Where one sign lies on the clip's timeline (seconds).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SignSpan {
    pub gloss: String,
    pub start: f32,
    pub end: f32,
}

/// Timed bone-rotation and morph-weight tracks for a sequence of signs.
#[derive(Debug, Clone, PartialEq)]
pub struct Clip {
    /// One track per avatar bone, in the avatar's skeleton order.
    pub bones: Vec<BoneTrack>,
    /// One track per avatar morph, in the avatar's morph order.
    pub morphs: Vec<MorphTrack>,
    /// The signs in performance order.
    pub signs: Vec<SignSpan>,
    /// Length of the clip in seconds.
    pub duration: f32,
}

/// The avatar's state at one instant: a rotation per bone and a weight per morph, in the
/// clip's track order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Pose {
    pub rotations: Vec<Quat>,
    pub morph_weights: Vec<f32>,
}

/// One sampled frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Frame number from 0.
    pub index: usize,
    /// Time in seconds.
    pub time: f32,
    pub pose: Pose,
}

impl Clip {
    /// Number of frames at `fps`: frame i starts at i / fps and the last one starts before the
    /// end of the clip (a clip of 1 s at 25 fps has 25 frames, as Animgen writes it). At least
    /// one frame, so that an empty clip still shows its pose.
    pub fn frame_count(&self, fps: f32) -> usize {
        let n = (self.duration * fps - 1e-3).ceil();
        if n.is_finite() && n >= 1.0 {
            n as usize
        } else {
            1
        }
    }

    /// The pose at time `t` seconds.
    pub fn sample(&self, t: f32) -> Pose {
        let mut pose = Pose::default();
        self.sample_into(t, &mut pose);
        pose
    }

    /// The pose at time `t`, written into `pose` (its buffers are reused).
    pub fn sample_into(&self, t: f32, pose: &mut Pose) {
        pose.rotations.clear();
        pose.rotations
            .extend(self.bones.iter().map(|b| b.rotation.sample(t)));
        pose.morph_weights.clear();
        pose.morph_weights
            .extend(self.morphs.iter().map(|m| m.weight.sample(t)));
    }

    /// Every frame at `fps`, in order. Sampling forward keeps a cursor per track, so a frame
    /// costs one interpolation per track.
    pub fn frames(&self, fps: f32) -> Frames<'_> {
        Frames::new(self, fps)
    }

    /// Indices of the bones whose rotation changes during the clip; only these need to be sent
    /// after the first frame.
    pub fn moving_bones(&self) -> Vec<usize> {
        self.bones
            .iter()
            .enumerate()
            .filter(|(_, b)| {
                let v = b.rotation.values();
                v.iter().any(|q| q.angle_between(v[0]) > 1e-6)
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// The sign playing at time `t` (the last sign that has started), if any.
    pub fn sign_at(&self, t: f32) -> Option<usize> {
        let started = self.signs.partition_point(|s| s.start <= t);
        started.checked_sub(1)
    }
}

/// Iterator over a clip's frames at a fixed rate; see [`Clip::frames`].
#[derive(Debug)]
pub struct Frames<'a> {
    clip: &'a Clip,
    fps: f32,
    next: usize,
    count: usize,
    /// Playheads of the tracks with more than one key, set at a frame sampled whole: after it
    /// only these tracks are sampled again.
    bone_heads: Vec<Playhead<'a, Quat>>,
    morph_heads: Vec<Playhead<'a, f32>>,
}

impl<'a> Frames<'a> {
    fn new(clip: &'a Clip, fps: f32) -> Self {
        let fps = if fps.is_finite() && fps > 0.0 {
            fps
        } else {
            25.0
        };
        Self {
            clip,
            fps,
            next: 0,
            count: clip.frame_count(fps),
            bone_heads: Vec::new(),
            morph_heads: Vec::new(),
        }
    }

    /// Sample the next frame into `pose`, reusing its buffers; returns the frame's index and
    /// time, or `None` at the end. The allocation-free form of `next()`. Pass the same pose
    /// every call: after the first frame, only tracks whose value may have changed (not constant,
    /// not held between equal keys) are written again.
    pub fn next_into(&mut self, pose: &mut Pose) -> Option<(usize, f32)> {
        if self.next >= self.count {
            return None;
        }
        let index = self.next;
        self.next += 1;
        let t = index as f32 / self.fps;
        let clip: &'a Clip = self.clip;
        let (bones, morphs) = (&clip.bones, &clip.morphs);
        let whole = index == 0
            || pose.rotations.len() != bones.len()
            || pose.morph_weights.len() != morphs.len();
        if whole {
            self.start_all(t, pose);
        } else {
            // `pose` holds the previous frame: only values that may have changed are sampled.
            for head in &mut self.bone_heads {
                if let Some(q) = head.step(t) {
                    pose.rotations[head.track as usize] = q;
                }
            }
            for head in &mut self.morph_heads {
                if let Some(w) = head.step(t) {
                    pose.morph_weights[head.track as usize] = w;
                }
            }
        }
        Some((index, t))
    }

    /// Samples every track at `t` into `pose` and sets the playheads up. Out of line: inlined,
    /// its registers made every later frame spill and reload its loop state on the stack.
    #[inline(never)]
    fn start_all(&mut self, t: f32, pose: &mut Pose) {
        let clip: &'a Clip = self.clip;
        pose.rotations.clear();
        self.bone_heads.clear();
        self.bone_heads.reserve(clip.bones.len());
        for (i, b) in clip.bones.iter().enumerate() {
            pose.rotations
                .push(start(&b.rotation, t, i, &mut self.bone_heads));
        }
        pose.morph_weights.clear();
        self.morph_heads.clear();
        for (i, m) in clip.morphs.iter().enumerate() {
            pose.morph_weights
                .push(start(&m.weight, t, i, &mut self.morph_heads));
        }
    }
}

/// The value of track `i` at `t`, with a playhead kept in `heads` unless the track is constant.
fn start<'a, T: Interpolate>(
    curve: &'a Curve<T>,
    t: f32,
    i: usize,
    heads: &mut Vec<Playhead<'a, T>>,
) -> T {
    if let Some(v) = curve.constant_value() {
        return v;
    }
    // As u32: a clip has one track per bone or morph, far fewer than 2^32.
    let (head, v) = Playhead::new(curve, t, i as u32);
    heads.push(head);
    v
}

impl Iterator for Frames<'_> {
    type Item = Frame;

    fn next(&mut self) -> Option<Frame> {
        let mut pose = Pose::default();
        let (index, time) = self.next_into(&mut pose)?;
        Some(Frame { index, time, pose })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.count - self.next;
        (left, Some(left))
    }
}

impl ExactSizeIterator for Frames<'_> {}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_sign_clip() -> Clip {
        Clip {
            bones: vec![
                BoneTrack {
                    bone: "ROOT".into(),
                    rest_translation: Vec3::ZERO,
                    rotation: Curve::constant(Quat::IDENTITY),
                },
                BoneTrack {
                    bone: "RWRI".into(),
                    rest_translation: Vec3::new(0.0, 0.2, 0.0),
                    rotation: Curve::new(
                        vec![0.0, 0.5, 1.0],
                        vec![Quat::IDENTITY, Quat::from_rotation_y(1.0), Quat::IDENTITY],
                    )
                    .unwrap(),
                },
            ],
            morphs: vec![MorphTrack {
                morph: "jawd".into(),
                weight: Curve::new(vec![0.6, 0.8], vec![0.0, 1.0]).unwrap(),
            }],
            signs: vec![
                SignSpan {
                    gloss: "a".into(),
                    start: 0.0,
                    end: 0.5,
                },
                SignSpan {
                    gloss: "b".into(),
                    start: 0.5,
                    end: 1.0,
                },
            ],
            duration: 1.0,
        }
    }

    #[test]
    fn frames_agree_with_random_access_sampling() {
        let clip = two_sign_clip();
        for fps in [10.0, 25.0, 60.0] {
            let frames: Vec<_> = clip.frames(fps).collect();
            assert_eq!(frames.len(), clip.frame_count(fps));
            for f in &frames {
                assert_eq!(f.pose, clip.sample(f.time), "fps {fps} frame {}", f.index);
            }
        }
    }

    #[test]
    fn next_into_with_a_reused_pose_agrees_with_random_access_sampling() {
        let clip = two_sign_clip();
        let mut pose = Pose::default();
        let mut frames = clip.frames(25.0);
        let mut n = 0;
        while let Some((index, t)) = frames.next_into(&mut pose) {
            assert_eq!(pose, clip.sample(t), "frame {index}");
            n += 1;
        }
        assert_eq!(n, clip.frame_count(25.0));
        // A pose left by another clip (other track counts) is filled whole.
        let mut other = Pose {
            rotations: vec![Quat::from_rotation_x(1.0); 5],
            morph_weights: vec![0.5; 3],
        };
        let mut frames = clip.frames(25.0);
        frames.next_into(&mut Pose::default());
        let (_, t) = frames.next_into(&mut other).unwrap();
        assert_eq!(other, clip.sample(t));
    }

    #[test]
    fn frame_count_covers_the_duration() {
        let mut clip = two_sign_clip();
        assert_eq!(clip.frame_count(25.0), 25);
        clip.duration = 1.01;
        assert_eq!(clip.frame_count(25.0), 26);
        clip.duration = 0.0;
        assert_eq!(clip.frame_count(25.0), 1);
    }

    #[test]
    fn only_changing_bones_move() {
        assert_eq!(two_sign_clip().moving_bones(), vec![1]);
    }

    #[test]
    fn sign_at_finds_the_current_sign() {
        let clip = two_sign_clip();
        assert_eq!(clip.sign_at(0.1), Some(0));
        assert_eq!(clip.sign_at(0.5), Some(1));
        assert_eq!(clip.sign_at(-1.0), None);
    }
}
