//! The avatardef binary (`avatardef.jarp` / `avatardef.arp`, version 3.1): model, reader,
//! writer, and mesh topology helpers (triangles, parts, link statistics).
//!
//! The layout is arp-format.md; every byte of a file is a field of [`AvatarDef`], so
//! [`write`] reproduces what [`read`] was given.
//!
//! ```
//! use signcast_avatar::avatardef::{self, AvatarDef};
//! let def = AvatarDef::default();
//! let bytes = avatardef::write(&def);
//! assert_eq!(avatardef::read(&bytes).unwrap(), def);
//! ```

mod model;
mod read;
mod topology;
mod write;

pub use model::*;
pub use read::{ReadError, ReadErrorKind, read};
pub use topology::{MeshStats, Part, Triangle};
pub use write::write;

/// The one version this module reads and writes.
pub const VERSION: &str = "3.1";

impl Default for AvatarDef {
    /// An empty version-3.1 definition (no mesh, no bones), e.g. to build test data on.
    fn default() -> Self {
        AvatarDef {
            version: VERSION.to_string(),
            scale: 1.0,
            vol_min: glam::Vec3::ZERO,
            vol_max: glam::Vec3::new(1.0, 1.8, 1.0),
            material_rgb: glam::Vec3::splat(0.75),
            skeleton_y_offset: 0.0,
            meshes: Vec::new(),
            init_pose: Vec::new(),
            skeleton: Vec::new(),
            ambient: Ambient::default(),
            texture: TextureRef::default(),
        }
    }
}

#[cfg(test)]
mod tests;
