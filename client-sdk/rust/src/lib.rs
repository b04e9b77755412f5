//! Client SDK for the signcast service.
//!
//! - [`transport`]: connect over gRPC ([`Client`]) or the WebSocket session endpoint
//!   ([`websocket_session`], binary protobuf); fetch an avatar's rig and glb.
//! - [`stream`]: decode the event stream (key frames, partial frames, sign marks) into full
//!   poses; [`playback`]: a playback clock with a jitter buffer.
//! - [`skinning`]: CPU linear-blend skinning of the avatar glb with glam (up to 4 weights per
//!   vertex, morph targets first), giving vertex positions and normals per frame.
//!
//! Decoding frames and playing them by the clock, on events built here rather than received:
//!
//! ```
//! use glam::Quat;
//! use signcast_client::{Decoded, Due, Playback, StreamDecoder};
//! use signcast_proto::{rotation, v1, v1::stream_event::Event};
//!
//! let ev = |e: Event| v1::StreamEvent { event: Some(e) };
//! let turn = Quat::from_rotation_y(0.5);
//! let events = [
//!     ev(Event::Header(v1::StreamHeader {
//!         bones: vec!["ROOT".into(), "RWRI".into()],
//!         morphs: vec!["jawd".into()],
//!         fps: 25.0,
//!         ..Default::default()
//!     })),
//!     ev(Event::ClipStart(v1::ClipStart { moving_bones: vec![1], frame_count: 2, ..Default::default() })),
//!     ev(Event::Frames(v1::FrameBatch { frames: vec![
//!         v1::Frame { index: 0, key: true, rotations: vec![rotation::encode([0.0, 0.0, 0.0, 1.0]); 2],
//!                     morph_weights: vec![0.5], ..Default::default() },
//!         v1::Frame { index: 1, time: 0.04, rotations: vec![rotation::encode(turn.to_array())],
//!                     ..Default::default() },
//!     ]})),
//! ];
//! let mut decoder = StreamDecoder::new();
//! let mut playback = Playback::new(0.0, 1.0);
//! for e in events {
//!     for d in decoder.apply(e).unwrap() {
//!         if let Decoded::Frame(f) = d {
//!             playback.push_frame(f);
//!         }
//!     }
//! }
//! playback.end_of_stream();
//! assert!(matches!(playback.poll(100.0), Due::Frame { .. }));
//! let Due::Frame { frame, .. } = playback.poll(100.04) else { panic!("frame 1 is due") };
//! assert_eq!(frame.index, 1);
//! assert!(frame.rotations[1].angle_between(turn) < 1e-3);
//! assert_eq!(frame.weights, vec![0.5]); // kept from the key frame
//! ```
//!
//! Skinning: `Model::from_glb(&asset.glb)?`, `model.bind(&header.bones, &header.morphs)`, then
//! per frame `skinner.set_pose(&binding, &frame.rotations, &frame.weights); skinner.skin()`.
//! See `examples/headless_player.rs` for a whole player.

pub mod playback;
pub mod rig;
pub mod skinning;
pub mod stream;
pub mod transport;

pub use playback::{Due, Playback};
pub use rig::{Rig, RigBone};
pub use skinning::{Binding, Model, SkinnedMesh, Skinner};
pub use stream::{Decoded, PoseFrame, SignEvent, StreamDecoder};
pub use transport::{Client, EventStream, SessionSender, websocket_session};

/// What can go wrong in the client.
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    #[error("cannot connect: {0}")]
    Connect(String),
    #[error("server call failed: {0}")]
    Rpc(#[from] tonic::Status),
    #[error("server error {code}: {message}")]
    Server { code: String, message: String },
    #[error("unexpected stream content: {0}")]
    Protocol(String),
    #[error("avatar glb: {0}")]
    Model(String),
    #[error("the session is closed")]
    Closed,
}
