//! SiGML to Clip for one avatar, within the configured limits: the one place the service
//! calls the front end and synthesis.

use glam::Quat;
use signcast_clip::{BoneTrack, Clip, Curve, MorphTrack, SignSpan};
use signcast_sigml::tree;

use super::config::Limits;
use super::errors::{ApiError, Kind};
use super::registry::AvatarEntry;

/// Why a SiGML document did not become a clip.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnimateError {
    #[error("the SiGML document is {size} bytes, more than the limit of {limit}")]
    TooLarge { size: usize, limit: usize },
    #[error("{line}:{column}: {message}")]
    Xml { line: u32, column: u32, message: String },
    #[error("{line}:{column}: {message}")]
    Sigml { line: u32, column: u32, sign: Option<usize>, message: String },
    #[error("sign {sign}: invalid HamNoSys: {message}")]
    Hamnosys { line: u32, column: u32, sign: usize, message: String },
    #[error("the document has {count} signs, more than the limit of {limit}")]
    TooManySigns { count: usize, limit: usize },
    #[error("the clip would last {seconds:.1} s, more than the limit of {limit} s")]
    TooLong { seconds: f32, limit: f32 },
    #[error("{}synthesis failed: {message}", sign.map(|s| format!("sign {s}: ")).unwrap_or_default())]
    Synthesis { sign: Option<usize>, message: String },
}

impl From<AnimateError> for ApiError {
    fn from(e: AnimateError) -> Self {
        let message = e.to_string();
        match e {
            AnimateError::TooLarge { .. } => ApiError::new(Kind::TooLarge, "too_large", message),
            AnimateError::Xml { line, column, .. } => {
                ApiError::new(Kind::InvalidArgument, "invalid_xml", message).at(line, column)
            }
            AnimateError::Sigml { line, column, sign, .. } => {
                let e = ApiError::new(Kind::InvalidArgument, "invalid_sigml", message).at(line, column);
                match sign {
                    Some(s) => e.in_sign(s),
                    None => e,
                }
            }
            AnimateError::Hamnosys { line, column, sign, .. } => {
                ApiError::new(Kind::InvalidArgument, "invalid_hamnosys", message)
                    .at(line, column)
                    .in_sign(sign)
            }
            AnimateError::TooManySigns { .. } => ApiError::new(Kind::TooLarge, "too_many_signs", message),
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

/// Turn `sigml` into a clip for `avatar`. Pure and synchronous; callers run it off the async
/// threads.
pub fn animate(avatar: &AvatarEntry, sigml: &[u8], limits: &Limits) -> Result<Clip, AnimateError> {
    if sigml.len() > limits.max_sigml_bytes {
        return Err(AnimateError::TooLarge { size: sigml.len(), limit: limits.max_sigml_bytes });
    }
    let root = tree::parse(sigml, tree::Limits::default()).map_err(|e| AnimateError::Xml {
        line: e.pos.line,
        column: e.pos.column,
        message: e.message,
    })?;
    if root.name != "sigml" {
        return Err(AnimateError::Sigml {
            line: root.pos.line,
            column: root.pos.column,
            sign: None,
            message: format!("expected <sigml> as the root element, found <{}>", root.name),
        });
    }
    let signs: Vec<&tree::Element> = root
        .children
        .iter()
        .filter(|c| matches!(c.name.as_str(), "hns_sign" | "hamgestural_sign"))
        .collect();
    if signs.len() > limits.max_signs {
        return Err(AnimateError::TooManySigns { count: signs.len(), limit: limits.max_signs });
    }
    if signs.is_empty() {
        return Err(AnimateError::Sigml {
            line: root.pos.line,
            column: root.pos.column,
            sign: None,
            message: "the document has no hns_sign or hamgestural_sign".into(),
        });
    }
    let clip = stand_in_synthesis(avatar, &signs);
    if clip.duration > limits.max_clip_seconds {
        return Err(AnimateError::TooLong { seconds: clip.duration, limit: limits.max_clip_seconds });
    }
    Ok(clip)
}

/// STAND-IN until signcast-synth lands: one second per sign, the right arm swinging about
/// its rest pose. It exercises the transport with the avatar's real skeleton; it is not
/// signing.
fn stand_in_synthesis(avatar: &AvatarEntry, signs: &[&tree::Element]) -> Clip {
    const SIGN_SECONDS: f32 = 1.0;
    let duration = SIGN_SECONDS * signs.len() as f32;
    let bones = avatar
        .bones
        .iter()
        .map(|b| {
            let rest = Quat::from_array(b.rest_rotation).normalize();
            let moving = b.name.starts_with('R') && b.name != "ROOT" && b.name != "REYE";
            let rotation = if moving {
                let keys = signs.len() * 4 + 1;
                let times: Vec<f32> = (0..keys).map(|k| k as f32 * SIGN_SECONDS / 4.0).collect();
                let values = (0..keys)
                    .map(|k| rest * Quat::from_rotation_x(0.4 * ((k as f32) * 1.3).sin()))
                    .collect();
                Curve::new(times, values).unwrap_or_else(|_| Curve::constant(rest))
            } else {
                Curve::constant(rest)
            };
            BoneTrack {
                bone: b.name.clone(),
                rest_translation: b.rest_translation.into(),
                rotation,
            }
        })
        .collect();
    let morphs = avatar
        .morphs
        .iter()
        .map(|m| MorphTrack { morph: m.clone(), weight: Curve::constant(0.0) })
        .collect();
    let signs = signs
        .iter()
        .enumerate()
        .map(|(i, s)| SignSpan {
            gloss: s.attr("gloss").unwrap_or_default().to_string(),
            start: i as f32 * SIGN_SECONDS,
            end: (i + 1) as f32 * SIGN_SECONDS,
        })
        .collect();
    Clip { bones, morphs, signs, duration }
}
