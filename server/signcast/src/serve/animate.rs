//! SiGML to Clip for one avatar, within the configured limits: the one place the service
//! calls the front end and synthesis.

use glam::Quat;
use signcast_clip::{BoneTrack, Clip, Curve, MorphTrack};
use signcast_sigml::tree;

use super::config::Limits;
use super::errors::{ApiError, Kind};
use super::registry::AvatarEntry;

/// Why a SiGML document did not become a clip.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnimateError {
    #[error("the SiGML document is {size} bytes, more than the limit of {limit}")]
    TooLarge { size: usize, limit: usize },
    // The message is the diagnostic's own text, which already starts with LINE:COL.
    #[error("{message}")]
    Xml {
        line: u32,
        column: u32,
        message: String,
    },
    #[error("{message}")]
    Sigml {
        line: u32,
        column: u32,
        sign: Option<usize>,
        message: String,
    },
    #[error("invalid HamNoSys: {message}")]
    Hamnosys {
        line: u32,
        column: u32,
        sign: usize,
        message: String,
    },
    #[error("the document has {count} signs, more than the limit of {limit}")]
    TooManySigns { count: usize, limit: usize },
    #[error("the clip would last {seconds:.1} s, more than the limit of {limit} s")]
    TooLong { seconds: f32, limit: f32 },
    #[error("{}synthesis failed: {message}", sign.map(|s| format!("sign {s}: ")).unwrap_or_default())]
    Synthesis {
        sign: Option<usize>,
        message: String,
    },
}

impl From<AnimateError> for ApiError {
    fn from(e: AnimateError) -> Self {
        let message = e.to_string();
        match e {
            AnimateError::TooLarge { .. } => ApiError::new(Kind::TooLarge, "too_large", message),
            AnimateError::Xml { line, column, .. } => {
                ApiError::new(Kind::InvalidArgument, "invalid_xml", message).at(line, column)
            }
            AnimateError::Sigml {
                line, column, sign, ..
            } => {
                let e =
                    ApiError::new(Kind::InvalidArgument, "invalid_sigml", message).at(line, column);
                match sign {
                    Some(s) => e.in_sign(s),
                    None => e,
                }
            }
            AnimateError::Hamnosys {
                line, column, sign, ..
            } => ApiError::new(Kind::InvalidArgument, "invalid_hamnosys", message)
                .at(line, column)
                .in_sign(sign),
            AnimateError::TooManySigns { .. } => {
                ApiError::new(Kind::TooLarge, "too_many_signs", message)
            }
            AnimateError::TooLong { .. } => ApiError::new(Kind::TooLarge, "clip_too_long", message),
            AnimateError::Synthesis { sign, .. } => {
                let e = ApiError::new(Kind::InvalidArgument, "synthesis_failed", message);
                match sign {
                    Some(s) => e.in_sign(s),
                    None => e,
                }
            }
        }
    }
}

/// Turn `sigml` into a clip for `avatar`: parse (HNS-SiGML, HamNoSys, gestural SiGML),
/// synthesise on the avatar's prepared rig, and put the tracks in the avatar's rig order.
/// Strict: any error in any sign fails the request, naming the sign and its position. Pure
/// and synchronous; callers run it off the async threads. Keyed at `fps`, the rate the clip
/// will be sampled at.
pub fn animate(
    avatar: &AvatarEntry,
    sigml: &[u8],
    limits: &Limits,
    fps: f32,
) -> Result<Animated, AnimateError> {
    if sigml.len() > limits.max_sigml_bytes {
        return Err(AnimateError::TooLarge {
            size: sigml.len(),
            limit: limits.max_sigml_bytes,
        });
    }
    let parsed = signcast_sigml::parse(sigml);
    if let Some(d) = parsed.diagnostics.iter().find(|d| d.is_error()) {
        return Err(classify(sigml, d));
    }
    let doc = &parsed.document;
    if doc.signs.len() > limits.max_signs {
        return Err(AnimateError::TooManySigns {
            count: doc.signs.len(),
            limit: limits.max_signs,
        });
    }
    if doc.signs.is_empty() {
        return Err(AnimateError::Sigml {
            line: 1,
            column: 1,
            sign: None,
            message: "the document has no sign".into(),
        });
    }
    let rig = avatar.rig().map_err(|message| AnimateError::Synthesis {
        sign: None,
        message,
    })?;
    let options = signcast_synth::Options { fps };
    let synthesis = signcast_synth::synthesize_with(doc, rig, &options);
    if let Some(f) = synthesis.failures.first() {
        let sign = doc
            .signs
            .get(f.index)
            .map_or(f.index, |s| s.source.sign_index);
        return Err(AnimateError::Synthesis {
            sign: Some(sign),
            message: format!("{:?}: {}", f.gloss, f.message),
        });
    }
    for w in &synthesis.warnings {
        tracing::info!(avatar = %avatar.name, "performed in part: {w}");
    }
    let clip = conform(synthesis.clip, avatar);
    if clip.duration.is_nan() || clip.duration > limits.max_clip_seconds {
        return Err(AnimateError::TooLong {
            seconds: clip.duration,
            limit: limits.max_clip_seconds,
        });
    }
    Ok(Animated {
        clip,
        warnings: synthesis.warnings,
    })
}

/// A clip and what of its SiGML was performed only in part (nothing failed: a failure is an
/// error). The warnings go to the client with the clip.
#[derive(Debug)]
pub struct Animated {
    pub clip: Clip,
    pub warnings: Vec<String>,
}

/// Name a front-end error: malformed XML, invalid HamNoSys (in an `hns_sign`), or other
/// SiGML problems.
fn classify(sigml: &[u8], d: &signcast_sigml::Diagnostic) -> AnimateError {
    let message = d.to_string();
    let Some(sign) = d.sign_index else {
        // No sign: the document itself. Malformed XML is the one case the tree cannot be built.
        return match tree::parse(sigml, tree::Limits::default()) {
            Err(_) => AnimateError::Xml {
                line: d.line,
                column: d.column,
                message,
            },
            Ok(_) => AnimateError::Sigml {
                line: d.line,
                column: d.column,
                sign: None,
                message,
            },
        };
    };
    // Which element the error is in: the last top-level element starting before it.
    let in_hns = tree::parse(sigml, tree::Limits::default())
        .ok()
        .is_some_and(|root| {
            root.name == "hns_sign"
                || root
                    .children
                    .iter()
                    .take_while(|c| c.pos.offset <= d.offset)
                    .last()
                    .is_some_and(|c| c.name == "hns_sign")
        });
    if in_hns {
        AnimateError::Hamnosys {
            line: d.line,
            column: d.column,
            sign,
            message,
        }
    } else {
        AnimateError::Sigml {
            line: d.line,
            column: d.column,
            sign: Some(sign),
            message,
        }
    }
}

/// Tracks in the avatar's rig order (the stream header's order): a bone synthesis did not
/// animate holds its rest rotation; a morph it did not drive stays at zero.
fn conform(clip: Clip, avatar: &AvatarEntry) -> Clip {
    let mut bones: Vec<Option<BoneTrack>> = clip.bones.into_iter().map(Some).collect();
    let mut take_bone = |name: &str| {
        bones
            .iter_mut()
            .find(|b| b.as_ref().is_some_and(|b| &*b.bone == name))
            .and_then(Option::take)
    };
    let bone_tracks = avatar
        .bones
        .iter()
        .map(|b| {
            take_bone(&b.name).unwrap_or_else(|| BoneTrack {
                bone: b.name.as_str().into(),
                rest_translation: b.rest_translation.into(),
                rotation: Curve::constant(Quat::from_array(b.rest_rotation).normalize()),
            })
        })
        .collect();
    let mut morphs: Vec<Option<MorphTrack>> = clip.morphs.into_iter().map(Some).collect();
    let morph_tracks = avatar
        .morphs
        .iter()
        .map(|m| {
            morphs
                .iter_mut()
                .find(|t| t.as_ref().is_some_and(|t| *t.morph == **m))
                .and_then(Option::take)
                .unwrap_or_else(|| MorphTrack {
                    morph: m.as_str().into(),
                    weight: Curve::constant(0.0),
                })
        })
        .collect();
    Clip {
        bones: bone_tracks,
        morphs: morph_tracks,
        signs: clip.signs,
        duration: clip.duration,
    }
}
