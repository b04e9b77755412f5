//! The wire contract of signcast: `proto/signcast.proto` compiled (with protox, no protoc)
//! into prost messages and tonic client/server code, plus the compact rotation encoding the
//! frames use.
//!
//! ```
//! use signcast_proto::rotation;
//!
//! let q = [0.0, 0.38268343, 0.0, 0.92387953]; // 45° about +Y, x y z w
//! let packed = rotation::encode(q);
//! assert!(packed < 1 << 50);
//! let back = rotation::decode(packed);
//! assert!(rotation::angle_between(q, back) < rotation::MAX_ANGLE_ERROR);
//! ```

/// Generated messages and services of package `signcast.v1`.
pub mod v1 {
    #![allow(clippy::all, missing_debug_implementations, rust_2018_idioms)]
    tonic::include_proto!("signcast.v1");
}

pub mod rotation;

pub use v1::*;
