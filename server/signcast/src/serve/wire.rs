//! Clips on the wire: the stream header, clip starts, and frames with rotations packed by
//! [`signcast_proto::rotation`] — every bone in a clip's first frame, then only the bones and
//! morphs that move.

use std::collections::VecDeque;
use std::sync::Arc;

use signcast_clip::Clip;
use signcast_proto::{rotation, v1};

/// Where each track's key search stopped, per clip being sent. A stream samples forward in
/// time, so picking up from here touches a key or two per track instead of a binary search
/// over all of them (which, over a thousand streams' clips, was a third of the server's time).
#[derive(Debug, Default)]
pub struct Cursors {
    bones: Vec<usize>,
    morphs: Vec<usize>,
}

/// Frames sampled ahead of time for a stream playing a clip forward, a chunk at a time.
/// Sampling a second of frames in one go reads each track's keys once, in order, where
/// sampling frame by frame across many streams' clips misses the cache on every key (profiled:
/// that was a third of the server's time at 500 paced streams).
#[derive(Debug, Default)]
pub struct Ahead {
    frames: VecDeque<v1::Frame>,
    cursors: Cursors,
}

/// Frames sampled per chunk.
const AHEAD: usize = 25;

/// A synthesised clip, shared by the streams and requests that send it, with what of its
/// SiGML was performed only in part.
#[derive(Debug, Clone)]
pub struct Synthesized {
    pub clip: Arc<Clip>,
    pub warnings: Arc<[String]>,
}

impl From<Arc<Clip>> for Synthesized {
    fn from(clip: Arc<Clip>) -> Self {
        Self {
            clip,
            warnings: Arc::from([]),
        }
    }
}

/// A clip ready to be sent at one frame rate.
#[derive(Debug)]
pub struct Plan {
    pub clip: Arc<Clip>,
    pub warnings: Arc<[String]>,
    pub fps: f32,
    pub frame_count: usize,
    pub moving_bones: Vec<usize>,
    pub moving_morphs: Vec<usize>,
}

impl Plan {
    pub fn new(clip: impl Into<Synthesized>, fps: f32) -> Self {
        let Synthesized { clip, warnings } = clip.into();
        let moving_bones = clip.moving_bones();
        let moving_morphs = clip
            .morphs
            .iter()
            .enumerate()
            .filter(|(_, m)| {
                let v = m.weight.values();
                v.iter()
                    .any(|w| v.first().is_some_and(|f| (w - f).abs() > 1e-6))
            })
            .map(|(i, _)| i)
            .collect();
        let frame_count = clip.frame_count(fps);
        Self {
            clip,
            warnings,
            fps,
            frame_count,
            moving_bones,
            moving_morphs,
        }
    }

    /// Clip time of frame `index`.
    pub fn time(&self, index: usize) -> f32 {
        index as f32 / self.fps
    }

    pub fn clip_start(&self, clip_no: u32) -> v1::ClipStart {
        v1::ClipStart {
            clip: clip_no,
            duration: self.clip.duration,
            frame_count: u32::try_from(self.frame_count).unwrap_or(u32::MAX),
            moving_bones: indices(&self.moving_bones),
            moving_morphs: indices(&self.moving_morphs),
            signs: spans(&self.clip),
            warnings: self.warnings.to_vec(),
        }
    }

    /// Frame `index`. Key frames carry every bone and morph; the others only the moving ones,
    /// and only those are sampled.
    pub fn frame(&self, clip_no: u32, index: usize, key: bool, cursors: &mut Cursors) -> v1::Frame {
        let t = self.time(index);
        let clip = &self.clip;
        cursors.bones.resize(clip.bones.len(), 0);
        cursors.morphs.resize(clip.morphs.len(), 0);
        let (bone_cursors, morph_cursors) = (&mut cursors.bones, &mut cursors.morphs);
        let mut rotation_of = |i: usize| {
            let track = clip.bones.get(i)?;
            let cursor = bone_cursors.get_mut(i)?;
            Some(rotation::encode(
                track.rotation.sample_from(t, cursor).to_array(),
            ))
        };
        let rotations = if key {
            (0..clip.bones.len()).filter_map(&mut rotation_of).collect()
        } else {
            self.moving_bones
                .iter()
                .filter_map(|&i| rotation_of(i))
                .collect()
        };
        let mut weight_of = |i: usize| {
            let track = clip.morphs.get(i)?;
            let cursor = morph_cursors.get_mut(i)?;
            Some(track.weight.sample_from(t, cursor))
        };
        let morph_weights = if key {
            (0..clip.morphs.len()).filter_map(&mut weight_of).collect()
        } else {
            self.moving_morphs
                .iter()
                .filter_map(|&i| weight_of(i))
                .collect()
        };
        v1::Frame {
            clip: clip_no,
            index: u32::try_from(index).unwrap_or(u32::MAX),
            time: t,
            key,
            rotations,
            morph_weights,
        }
    }

    /// Frame `index` of a stream playing forward; non-key frames come from chunks sampled
    /// ahead in `ahead` (refilled when `index` is not the next one there, e.g. after a seek).
    pub fn next_frame(
        &self,
        clip_no: u32,
        index: usize,
        key: bool,
        ahead: &mut Ahead,
    ) -> v1::Frame {
        if key {
            return self.frame(clip_no, index, true, &mut ahead.cursors);
        }
        while ahead
            .frames
            .front()
            .is_some_and(|f| (f.index as usize) < index)
        {
            ahead.frames.pop_front();
        }
        if ahead
            .frames
            .front()
            .is_none_or(|f| f.index as usize != index)
        {
            ahead.frames.clear();
            let end = index.saturating_add(AHEAD).min(self.frame_count);
            for i in index..end {
                let f = self.frame(clip_no, i, false, &mut ahead.cursors);
                ahead.frames.push_back(f);
            }
        }
        match ahead.frames.pop_front() {
            Some(f) => f,
            // Past the end of the clip: sample it directly, as before.
            None => self.frame(clip_no, index, false, &mut ahead.cursors),
        }
    }

    /// The whole clip as one message.
    pub fn to_proto(&self, avatar: &str) -> v1::Clip {
        let mut cursors = Cursors::default();
        v1::Clip {
            avatar: avatar.to_string(),
            fps: self.fps,
            duration: self.clip.duration,
            bones: self.clip.bones.iter().map(|b| b.bone.to_string()).collect(),
            morphs: self
                .clip
                .morphs
                .iter()
                .map(|m| m.morph.to_string())
                .collect(),
            moving_bones: indices(&self.moving_bones),
            moving_morphs: indices(&self.moving_morphs),
            signs: spans(&self.clip),
            frames: (0..self.frame_count)
                .map(|i| self.frame(0, i, i == 0, &mut cursors))
                .collect(),
            warnings: self.warnings.to_vec(),
        }
    }
}

/// The stream header for an avatar's clips.
pub fn header(avatar: &str, clip: &Clip, fps: f32, speed: f32, mode: v1::Mode) -> v1::StreamHeader {
    v1::StreamHeader {
        avatar: avatar.to_string(),
        bones: clip.bones.iter().map(|b| b.bone.to_string()).collect(),
        morphs: clip.morphs.iter().map(|m| m.morph.to_string()).collect(),
        fps,
        speed,
        mode: mode as i32,
        rotation_encoding: rotation::ENCODING.to_string(),
    }
}

fn indices(v: &[usize]) -> Vec<u32> {
    v.iter().filter_map(|&i| u32::try_from(i).ok()).collect()
}

fn spans(clip: &Clip) -> Vec<v1::SignSpan> {
    clip.signs
        .iter()
        .map(|s| v1::SignSpan {
            gloss: s.gloss.clone(),
            start: s.start,
            end: s.end,
        })
        .collect()
}

/// Rebuild every frame's full pose from a wire clip, the way a client does: key frames set
/// all bones, later frames only the moving ones. Used by tests on both sides of the wire.
#[cfg(test)]
pub fn replay(clip: &v1::Clip) -> Vec<Vec<[f32; 4]>> {
    let mut current = vec![[0.0, 0.0, 0.0, 1.0]; clip.bones.len()];
    let mut out = Vec::new();
    for f in &clip.frames {
        if f.key {
            for (slot, &p) in current.iter_mut().zip(&f.rotations) {
                *slot = rotation::decode(p);
            }
        } else {
            for (&i, &p) in clip.moving_bones.iter().zip(&f.rotations) {
                if let Some(slot) = current.get_mut(i as usize) {
                    *slot = rotation::decode(p);
                }
            }
        }
        out.push(current.clone());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};
    use signcast_clip::{BoneTrack, Curve, MorphTrack, SignSpan};

    fn clip() -> Clip {
        Clip {
            bones: vec![
                BoneTrack {
                    bone: "ROOT".into(),
                    rest_translation: Vec3::ZERO,
                    rotation: Curve::constant(Quat::from_rotation_y(0.3)),
                },
                BoneTrack {
                    bone: "RWRI".into(),
                    rest_translation: Vec3::Y,
                    rotation: Curve::new(
                        vec![0.0, 1.0, 2.0],
                        vec![
                            Quat::IDENTITY,
                            Quat::from_rotation_x(1.2),
                            Quat::from_rotation_z(-0.7),
                        ],
                    )
                    .unwrap(),
                },
                BoneTrack {
                    bone: "HEAD".into(),
                    rest_translation: Vec3::Y,
                    rotation: Curve::constant(Quat::from_rotation_z(0.1)),
                },
            ],
            morphs: vec![
                MorphTrack {
                    morph: "jaw".into(),
                    weight: Curve::new(vec![0.0, 2.0], vec![0.0, 1.0]).unwrap(),
                },
                MorphTrack {
                    morph: "blnk".into(),
                    weight: Curve::constant(0.25),
                },
            ],
            signs: vec![SignSpan {
                gloss: "a".into(),
                start: 0.0,
                end: 2.0,
            }],
            duration: 2.0,
        }
    }

    #[test]
    fn frames_sampled_ahead_are_the_frames_sampled_one_by_one() {
        let c = Arc::new(clip());
        let plan = Plan::new(c.clone(), 25.0);
        let mut ahead = Ahead::default();
        // In order, with a gap (skipped frames), across a chunk boundary, back (a seek), and
        // to the last frame.
        let order = [0, 1, 2, 7, 8, 30, 31, 3, 4, 49];
        for (n, &i) in order.iter().enumerate() {
            let key = n == 0;
            let got = plan.next_frame(0, i, key, &mut ahead);
            assert_eq!(got.index as usize, i);
            assert_eq!(got.key, key);
            assert_eq!(got.rotations.len(), if key { 3 } else { 1 }, "frame {i}");
            let truth = c.sample(i as f32 / 25.0);
            let bones: Vec<usize> = if key { vec![0, 1, 2] } else { vec![1] };
            for (&b, &packed) in bones.iter().zip(&got.rotations) {
                let err = rotation::angle_between(
                    rotation::decode(packed),
                    truth.rotations[b].to_array(),
                );
                assert!(err < rotation::MAX_ANGLE_ERROR, "frame {i} bone {b}: {err}");
            }
            // Morph 0 (jaw) moves: first in key frames and non-key frames alike.
            assert!(
                (got.morph_weights[0] - truth.morph_weights[0]).abs() < 1e-6,
                "frame {i}"
            );
        }
    }

    #[test]
    fn only_moving_bones_after_the_key_frame_and_replay_matches_sampling() {
        let c = Arc::new(clip());
        let plan = Plan::new(c.clone(), 25.0);
        assert_eq!(plan.moving_bones, vec![1]);
        assert_eq!(plan.moving_morphs, vec![0]);
        let wire = plan.to_proto("t");
        assert_eq!(wire.frames.len(), 50);
        assert!(wire.frames[0].key);
        assert_eq!(wire.frames[0].rotations.len(), 3);
        assert_eq!(wire.frames[0].morph_weights, vec![0.0, 0.25]);
        assert!(
            wire.frames[1..]
                .iter()
                .all(|f| !f.key && f.rotations.len() == 1 && f.morph_weights.len() == 1)
        );
        for (i, pose) in replay(&wire).iter().enumerate() {
            let truth = c.sample(i as f32 / 25.0);
            for (b, q) in pose.iter().enumerate() {
                let err = rotation::angle_between(*q, truth.rotations[b].to_array());
                assert!(err < rotation::MAX_ANGLE_ERROR, "frame {i} bone {b}: {err}");
            }
        }
    }
}
