//! Clip export formats for `signcast animate --format bvh|vtt|gltf`:
//!
//! - [`to_bvh`]: Biovision BVH motion (skeleton from the clip's rest offsets, ZXY Euler angles);
//! - [`to_vtt`]: WebVTT captions, one cue per sign with its gloss;
//! - [`to_gltf_with_animation`]: the avatar glb with the clip as a glTF animation (rotation
//!   and morph-weight channels).
//!
//! ```
//! use glam::{Quat, Vec3};
//! use signcast_clip::{BoneTrack, Clip, Curve, SignSpan};
//!
//! let clip = Clip {
//!     bones: vec![
//!         BoneTrack { bone: "ROOT".into(), rest_translation: Vec3::ZERO, rotation: Curve::constant(Quat::IDENTITY) },
//!         BoneTrack {
//!             bone: "RWRI".into(),
//!             rest_translation: Vec3::new(0.0, 0.25, 0.0),
//!             rotation: Curve::new(vec![0.0, 1.0], vec![Quat::IDENTITY, Quat::from_rotation_x(1.0)]).unwrap(),
//!         },
//!     ],
//!     morphs: vec![],
//!     signs: vec![SignSpan { gloss: "hello".into(), start: 0.0, end: 1.0 }],
//!     duration: 1.0,
//! };
//! let bvh = signcast_export::to_bvh(&clip, &[None, Some(0)], 25.0).unwrap();
//! assert!(bvh.contains("ROOT ROOT") && bvh.contains("JOINT RWRI") && bvh.contains("Frames: 25"));
//! let vtt = signcast_export::to_vtt(&clip);
//! assert!(vtt.starts_with("WEBVTT\n") && vtt.contains("00:00:00.000 --> 00:00:01.000\nhello"));
//! ```

mod bvh;
mod gltf_anim;
mod vtt;

pub use bvh::to_bvh;
pub use gltf_anim::to_gltf_with_animation;
pub use vtt::to_vtt;

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("rig: {0}")]
    Rig(String),
    #[error("frame rate must be positive and finite, got {0}")]
    FrameRate(f32),
    #[error("glb: {0}")]
    Glb(String),
    #[error("no clip bone or morph names a node or morph target of the glb")]
    NothingToAnimate,
}
