//! Decoding a signcast event stream into full poses: the header names the bones and morphs,
//! each clip's first frame is a key frame, and later frames carry only the clip's moving bones
//! and morphs (see the top of `signcast.proto`).

use glam::Quat;
use signcast_proto::rotation;
use signcast_proto::v1::{self, stream_event::Event};

use crate::ClientError;

/// One decoded frame: every bone's rotation and every morph's weight, in header order.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFrame {
    pub clip: u32,
    pub index: u32,
    /// Clip time, seconds.
    pub time: f32,
    /// Time on the stream's timeline (clips laid end to end), seconds.
    pub timeline: f64,
    pub rotations: Vec<Quat>,
    pub weights: Vec<f32>,
}

/// A sign starting or ending, placed on the stream timeline.
#[derive(Debug, Clone, PartialEq)]
pub struct SignEvent {
    pub start: bool,
    pub clip: u32,
    pub sign: u32,
    pub gloss: String,
    pub timeline: f64,
}

/// What one stream event means to a player.
#[derive(Debug, Clone, PartialEq)]
pub enum Decoded {
    Header(v1::StreamHeader),
    ClipStart(v1::ClipStart),
    Frame(PoseFrame),
    Sign(SignEvent),
    Lagging(v1::Lagging),
    State(v1::State),
    End(v1::End),
}

/// Keeps the current full pose and applies partial frames to it.
#[derive(Debug, Default)]
pub struct StreamDecoder {
    header: Option<v1::StreamHeader>,
    clip: Option<v1::ClipStart>,
    /// Timeline time at which the current clip starts.
    clip_offset: f64,
    rotations: Vec<Quat>,
    weights: Vec<f32>,
}

impl StreamDecoder {
    pub fn new() -> Self {
        Self::default()
    }

    /// The stream header, once received.
    pub fn header(&self) -> Option<&v1::StreamHeader> {
        self.header.as_ref()
    }

    /// Apply one stream event; frames come out as full poses.
    ///
    /// # Errors
    /// [`ClientError::Server`] for an error event, [`ClientError::Protocol`] for frames
    /// before a header or clip start, an unknown rotation encoding, or a frame whose value
    /// counts do not match the header (key frame) or the clip's moving lists.
    pub fn apply(&mut self, ev: v1::StreamEvent) -> Result<Vec<Decoded>, ClientError> {
        let Some(ev) = ev.event else {
            return Ok(Vec::new());
        };
        Ok(match ev {
            Event::Header(h) => {
                if !h.rotation_encoding.is_empty() && h.rotation_encoding != rotation::ENCODING {
                    return Err(ClientError::Protocol(format!(
                        "rotation encoding {:?} is not {:?}",
                        h.rotation_encoding,
                        rotation::ENCODING
                    )));
                }
                self.rotations = vec![Quat::IDENTITY; h.bones.len()];
                self.weights = vec![0.0; h.morphs.len()];
                self.header = Some(h.clone());
                vec![Decoded::Header(h)]
            }
            Event::ClipStart(c) => {
                if self.header.is_none() {
                    return Err(ClientError::Protocol(
                        "clip start before the stream header".into(),
                    ));
                }
                if let Some(prev) = &self.clip {
                    self.clip_offset += f64::from(prev.duration);
                }
                self.clip = Some(c.clone());
                vec![Decoded::ClipStart(c)]
            }
            Event::Frames(batch) => {
                let mut out = Vec::with_capacity(batch.frames.len());
                for f in batch.frames {
                    out.push(Decoded::Frame(self.frame(f)?));
                }
                out
            }
            Event::Sign(s) => vec![Decoded::Sign(SignEvent {
                start: s.kind == v1::sign_mark::Kind::Start as i32,
                clip: s.clip,
                sign: s.sign,
                gloss: s.gloss,
                timeline: self.clip_offset + f64::from(s.time),
            })],
            Event::Lagging(l) => vec![Decoded::Lagging(l)],
            Event::State(s) => vec![Decoded::State(s)],
            Event::End(e) => vec![Decoded::End(e)],
            Event::Error(e) => {
                return Err(ClientError::Server {
                    code: e.code,
                    message: e.message,
                });
            }
        })
    }

    fn frame(&mut self, f: v1::Frame) -> Result<PoseFrame, ClientError> {
        let Some(clip) = &self.clip else {
            return Err(ClientError::Protocol(format!(
                "frame {} before any clip start",
                f.index
            )));
        };
        let at = || format!("clip {} frame {}", f.clip, f.index);
        if f.key {
            if f.rotations.len() != self.rotations.len()
                || f.morph_weights.len() != self.weights.len()
            {
                return Err(ClientError::Protocol(format!(
                    "{}: key frame has {} rotations and {} weights, the header {} bones and {} morphs",
                    at(),
                    f.rotations.len(),
                    f.morph_weights.len(),
                    self.rotations.len(),
                    self.weights.len()
                )));
            }
            for (slot, &r) in self.rotations.iter_mut().zip(&f.rotations) {
                *slot = Quat::from_array(rotation::decode(r));
            }
            self.weights.copy_from_slice(&f.morph_weights);
        } else {
            if f.rotations.len() != clip.moving_bones.len()
                || f.morph_weights.len() != clip.moving_morphs.len()
            {
                return Err(ClientError::Protocol(format!(
                    "{}: {} rotations and {} weights for {} moving bones and {} moving morphs",
                    at(),
                    f.rotations.len(),
                    f.morph_weights.len(),
                    clip.moving_bones.len(),
                    clip.moving_morphs.len()
                )));
            }
            for (&b, &r) in clip.moving_bones.iter().zip(&f.rotations) {
                let slot = self.rotations.get_mut(b as usize).ok_or_else(|| {
                    ClientError::Protocol(format!("{}: moving bone {b} is not in the header", at()))
                })?;
                *slot = Quat::from_array(rotation::decode(r));
            }
            for (&m, &w) in clip.moving_morphs.iter().zip(&f.morph_weights) {
                let slot = self.weights.get_mut(m as usize).ok_or_else(|| {
                    ClientError::Protocol(format!(
                        "{}: moving morph {m} is not in the header",
                        at()
                    ))
                })?;
                *slot = w;
            }
        }
        Ok(PoseFrame {
            clip: f.clip,
            index: f.index,
            time: f.time,
            timeline: self.clip_offset + f64::from(f.time),
            rotations: self.rotations.clone(),
            weights: self.weights.clone(),
        })
    }
}
