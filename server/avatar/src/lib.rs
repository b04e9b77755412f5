//! Signing avatars: JASigning ARP files read, validated, written back and exported to glTF.
//!
//! (Crate-level example to be written when the `Avatar` loader lands.)

pub mod asd;
pub mod avatardef;
pub mod config;
pub mod gltf_export;
pub mod nonmanuals;
pub mod skinning;
pub mod validate;
