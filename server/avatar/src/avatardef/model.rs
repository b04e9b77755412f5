//! In-memory model of an avatardef file (version 3.1), one field per field of the file.
//!
//! Every byte of a file maps to a field here, so `write(&read(bytes)?) == bytes`. Units are the
//! file's internal units (see [`AvatarDef::units_per_metre`]); names keep their raw bytes.

use glam::{Quat, Vec2, Vec3};
use std::fmt;

/// A four-character code (`cc4` in the file): 4 raw bytes, shorter names padded with 0x00.
///
/// Kept as raw bytes so that a write reproduces the file exactly.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct FourCC(pub [u8; 4]);

impl FourCC {
    /// The "no name" code (four zero bytes), used as the parent of the root bone.
    pub const NONE: FourCC = FourCC([0; 4]);

    /// The first four bytes of `name` (Latin-1; characters above U+00FF become `?`),
    /// zero-padded — the same reduction the JASigning players apply to every name.
    pub fn from_name(name: &str) -> FourCC {
        let mut b = [0u8; 4];
        for (slot, c) in b.iter_mut().zip(name.chars()) {
            *slot = u8::try_from(u32::from(c)).unwrap_or(b'?');
        }
        FourCC(b)
    }

    /// True for the all-zero code.
    pub fn is_none(&self) -> bool {
        self.0 == [0; 4]
    }

    /// The name with trailing zero bytes removed, each byte read as Latin-1.
    pub fn name(&self) -> String {
        let end = self.0.iter().rposition(|&b| b != 0).map_or(0, |i| i + 1);
        self.0.iter().take(end).map(|&b| char::from(b)).collect()
    }
}

impl fmt::Debug for FourCC {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "FourCC({:?})", self.name())
    }
}

impl fmt::Display for FourCC {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A whole avatardef file (arp-format.md §2).
#[derive(Debug, Clone, PartialEq)]
pub struct AvatarDef {
    /// Version string; only `"3.1"` is read and written.
    pub version: String,
    /// Factor on morph displacements (1.0 in the samples).
    pub scale: f32,
    /// Reference volume, minimum corner (internal units).
    pub vol_min: Vec3,
    /// Reference volume, maximum corner. Not the mesh bounding box.
    pub vol_max: Vec3,
    /// Material reflectance RGB.
    pub material_rgb: Vec3,
    /// Read and written; not applied by the players (0 in all samples).
    pub skeleton_y_offset: f32,
    /// Meshes (exactly one in every sample; clients draw only the first).
    pub meshes: Vec<Mesh>,
    /// Neutral pose (one TR set per bone, skeleton order) the players use as default frame.
    pub init_pose: Vec<TrSet>,
    /// Bones in file order: depth first, every parent before its children.
    pub skeleton: Vec<Bone>,
    /// Idle animation (eye blinks, breathing of spine and head).
    pub ambient: Ambient,
    /// Texture reference; the last section of the file.
    pub texture: TextureRef,
}

impl AvatarDef {
    /// The standard avatar height, 1.8 m, that `volMax.y − volMin.y` stands for (§2).
    pub const STANDARD_HEIGHT_M: f32 = 1.8;

    /// Internal units per metre as the players compute it: `(volMax.y − volMin.y) / 1.8`.
    /// Close to `1 / asd.xml skeleton@scale` (exact to 4 digits for most avatars); prefer the
    /// asd scale when it is available.
    pub fn units_per_metre(&self) -> f32 {
        (self.vol_max.y - self.vol_min.y) / Self::STANDARD_HEIGHT_M
    }

    /// Index of the bone named `name` in [`AvatarDef::skeleton`].
    pub fn bone_index(&self, name: FourCC) -> Option<usize> {
        self.skeleton.iter().position(|b| b.name == name)
    }

    /// Parent index of every bone (None for a root, or for a parent name not found before it).
    pub fn parent_indices(&self) -> Vec<Option<usize>> {
        let mut out = Vec::with_capacity(self.skeleton.len());
        for (i, b) in self.skeleton.iter().enumerate() {
            let p = if b.parent.is_none() {
                None
            } else {
                self.skeleton
                    .iter()
                    .take(i)
                    .position(|q| q.name == b.parent)
            };
            out.push(p);
        }
        out
    }
}

/// One mesh (§3): skinned points, one triangle strip, seam duplicates, UVs, morph targets.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// 0.0 in all samples; purpose unknown.
    pub lod_range: f32,
    /// The real (skinned) vertices, P of them.
    pub vertices: Vec<Vertex>,
    /// One triangle strip over the expanded vertex list (points, then duplicates).
    /// Sub-strips are joined by repeated indices (degenerate triangles).
    pub strip: Vec<u16>,
    /// GL vertex `P + j` is a copy of point `dup_source[j]` (a texture seam). Each value < P.
    pub dup_source: Vec<u32>,
    /// One UV per GL vertex (P + D), GL convention: v = 0 at the bottom of the image.
    pub uvs: Vec<Vec2>,
    /// Morph targets (shape keys).
    pub morphs: Vec<Morph>,
}

/// A skinned vertex (§3.1): 1..4 links in the samples.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Vertex {
    /// Per-bone links; the file stores them as one array per field.
    pub links: Vec<Link>,
}

/// One bone influence on a vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Bone name (a `str` in the file, 4 characters in practice).
    pub bone: String,
    /// Position of the vertex in the bind-pose frame of the bone (bone-local, bone along +X).
    pub offset: Vec3,
    /// Vertex normal in the same bone-local frame (unit; a few samples hold zero).
    pub normal: Vec3,
    /// Skin weight; the weights of a vertex sum to 1 (zero weights occur).
    pub weight: f32,
    /// Bone-end distance (`xDistances`), usually `max(0, offset.x)`; used for arm twist.
    pub dist: f32,
}

/// A morph target (§3.2).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Morph {
    /// 2–4 character name, as referenced from nonmanuals.xml.
    pub name: String,
    /// Displaced vertices.
    pub entries: Vec<MorphEntry>,
}

/// One displaced vertex of a morph target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorphEntry {
    /// Point index (< P); duplicates follow their source.
    pub vertex: u32,
    /// Meaning unknown; ignored by both players.
    pub weight: f32,
    /// Displacement at amount 1.0, in the head morph frame `Rw(HEAD)·Rz(−90°)` (§8.2).
    pub offset: Vec3,
    /// Unit normal of the fully displaced vertex, same frame.
    pub normal: Vec3,
}

/// A bone's name, translation and rotation (a TRSet: init pose and ambient frames).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrSet {
    /// Bone name.
    pub bone: FourCC,
    /// Translation in the parent frame (internal units).
    pub translation: Vec3,
    /// Local rotation relative to the parent.
    pub rotation: Quat,
}

/// A skeleton bone (§4.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bone {
    /// Bone name, e.g. `ROOT`, `HEAD`.
    pub name: FourCC,
    /// Parent name; [`FourCC::NONE`] for the root.
    pub parent: FourCC,
    /// Bone origin in the parent frame (internal units); usually `(parent length, 0, 0)`.
    pub translation: Vec3,
    /// Bind-pose local rotation: the pose the vertex offsets refer to.
    pub rotation: Quat,
    /// Inverse of the twist-about-X part of the init-pose rotation, `(x, 0, 0, w)`.
    pub inv_init_rot_x: Quat,
    /// Length along local +X.
    pub length: f32,
}

/// The idle animation (§5), played at `fps`, frame k at `k·1000/fps` ms.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ambient {
    /// Frames per second (25 in the samples). Not stored when there are no frames: reading a
    /// file with zero frames gives 0.0, and writing ignores it when `frames` is empty.
    pub fps: f32,
    /// The frames.
    pub frames: Vec<AmbientFrame>,
}

/// One idle-animation frame: morph amounts and bone TR sets.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AmbientFrame {
    /// Morph amounts.
    pub morphs: Vec<MorphAmount>,
    /// Bone TR sets (only rotations of non-root bones are used by the players).
    pub bones: Vec<TrSet>,
}

/// A morph name with an amount.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorphAmount {
    /// Morph name as a 4cc.
    pub morph: FourCC,
    /// Amount (0 = off, 1 = full).
    pub amount: f32,
}

/// Texture reference (§6).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TextureRef {
    /// File name relative to the avatar folder (e.g. `anna.png`).
    pub file_name: String,
    /// The 12 flag bytes: see the `FLAG_*` constants.
    pub flags: [bool; 12],
    /// Embedded image bytes when [`TextureRef::FLAG_EMBEDDED`] is set (no sample does this).
    pub embedded: Option<EmbeddedImage>,
}

impl TextureRef {
    /// Index of the "embedded" flag.
    pub const FLAG_EMBEDDED: usize = 0;
    /// Index of the "gzip-compressed" flag.
    pub const FLAG_COMPRESSED: usize = 1;
    /// Index of the "PNG" flag.
    pub const FLAG_PNG: usize = 2;
    /// Index of the "TGA" flag (rejected by the Java player).
    pub const FLAG_TGA: usize = 3;
    /// Index of the "JIB" (raw RGBA) flag.
    pub const FLAG_JIB: usize = 4;
    /// Index of the "flipped" flag.
    pub const FLAG_FLIPPED: usize = 5;

    /// True when the image is embedded in the file.
    pub fn is_embedded(&self) -> bool {
        self.flags[Self::FLAG_EMBEDDED]
    }

    /// True when the image is PNG (flag set, or neither PNG nor JIB set, as Java assumes).
    pub fn is_png(&self) -> bool {
        self.flags[Self::FLAG_PNG] || !self.flags[Self::FLAG_JIB]
    }
}

/// An embedded texture (layouts from the Java reader only; unverified on data).
#[derive(Debug, Clone, PartialEq)]
pub enum EmbeddedImage {
    /// A PNG file (`i32` n + n bytes).
    Png(Vec<u8>),
    /// A JIB image, kept as the raw bytes to the end of the file (its inner layout,
    /// possibly gzip-compressed, is not decoded here).
    JibRaw(Vec<u8>),
}
