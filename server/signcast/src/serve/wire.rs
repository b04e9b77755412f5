//! Clips on the wire: the stream header, clip starts, and frames with rotations packed by
//! [`signcast_proto::rotation`] — every bone in a clip's first frame, then only the bones and
//! morphs that move.

use std::sync::Arc;

use signcast_clip::{Clip, Pose};
use signcast_proto::{rotation, v1};

/// A clip ready to be sent at one frame rate.
#[derive(Debug)]
pub struct Plan {
    pub clip: Arc<Clip>,
    pub fps: f32,
    pub frame_count: usize,
    pub moving_bones: Vec<usize>,
    pub moving_morphs: Vec<usize>,
}

impl Plan {
    pub fn new(clip: Arc<Clip>, fps: f32) -> Self {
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
        }
    }

    /// Frame `index`, sampled into `pose` (buffers reused). Key frames carry every bone and
    /// morph.
    pub fn frame(&self, clip_no: u32, index: usize, key: bool, pose: &mut Pose) -> v1::Frame {
        let t = self.time(index);
        self.clip.sample_into(t, pose);
        let (rotations, morph_weights) = if key {
            (
                pose.rotations
                    .iter()
                    .map(|q| rotation::encode(q.to_array()))
                    .collect(),
                pose.morph_weights.clone(),
            )
        } else {
            (
                self.moving_bones
                    .iter()
                    .filter_map(|&i| pose.rotations.get(i))
                    .map(|q| rotation::encode(q.to_array()))
                    .collect(),
                self.moving_morphs
                    .iter()
                    .filter_map(|&i| pose.morph_weights.get(i).copied())
                    .collect(),
            )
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

    /// The whole clip as one message.
    pub fn to_proto(&self, avatar: &str) -> v1::Clip {
        let mut pose = Pose::default();
        v1::Clip {
            avatar: avatar.to_string(),
            fps: self.fps,
            duration: self.clip.duration,
            bones: self.clip.bones.iter().map(|b| b.bone.clone()).collect(),
            morphs: self.clip.morphs.iter().map(|m| m.morph.clone()).collect(),
            moving_bones: indices(&self.moving_bones),
            moving_morphs: indices(&self.moving_morphs),
            signs: spans(&self.clip),
            frames: (0..self.frame_count)
                .map(|i| self.frame(0, i, i == 0, &mut pose))
                .collect(),
        }
    }
}

/// The stream header for an avatar's clips.
pub fn header(avatar: &str, clip: &Clip, fps: f32, speed: f32, mode: v1::Mode) -> v1::StreamHeader {
    v1::StreamHeader {
        avatar: avatar.to_string(),
        bones: clip.bones.iter().map(|b| b.bone.clone()).collect(),
        morphs: clip.morphs.iter().map(|m| m.morph.clone()).collect(),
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
