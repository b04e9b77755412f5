//! Reader for version 3.1. Checks every count against the bytes left before allocating, and
//! every index against the list it points into, so any input gives a value or a [`ReadError`].

use super::VERSION;
use super::model::*;
use glam::{Quat, Vec2, Vec3};

/// Why a file could not be read, and where: the section (e.g. `mesh 0, vertex 1234, links`)
/// and the byte offset of the field that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("avatardef: {section}, at byte {offset}: {kind}")]
pub struct ReadError {
    /// Human-readable path of the field, e.g. `skeleton, bone 5`.
    pub section: String,
    /// Byte offset of the field (or count) that failed.
    pub offset: usize,
    /// What went wrong.
    pub kind: ReadErrorKind,
}

/// The kind of a [`ReadError`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReadErrorKind {
    /// The file ends inside a field.
    #[error("file ends: {needed} bytes needed, {available} left")]
    Truncated {
        /// Bytes the field needs.
        needed: usize,
        /// Bytes left in the file.
        available: usize,
    },
    /// A count is negative.
    #[error("negative count {0}")]
    NegativeCount(i32),
    /// A count whose records cannot fit in the rest of the file.
    #[error("count {count} needs at least {min_bytes} bytes, only {remaining} left")]
    CountTooLarge {
        /// The count read.
        count: usize,
        /// count × smallest record size.
        min_bytes: u64,
        /// Bytes left after the count.
        remaining: usize,
    },
    /// A boolean byte other than 0 or 1.
    #[error("boolean byte {0:#04x} is neither 0 nor 1")]
    BadBool(u8),
    /// A version other than 3.1.
    #[error("unsupported version {0:?} (only \"3.1\" is read)")]
    UnsupportedVersion(String),
    /// An index (duplicate source, strip index, morph vertex) out of range.
    #[error("index {index} out of range (must be below {limit})")]
    IndexOutOfRange {
        /// The index read.
        index: i64,
        /// The exclusive upper limit.
        limit: usize,
    },
    /// The UV count differs from points + duplicates.
    #[error("uv count {found}, expected points + duplicates = {expected}")]
    UvCountMismatch {
        /// The count read.
        found: usize,
        /// P + D.
        expected: usize,
    },
    /// Bytes follow the texture section, which ends the file.
    #[error("{0} unexpected bytes after the end of the file's last section")]
    TrailingBytes(usize),
}

/// A failure before its section is known; the section text is built only on error.
struct Fault {
    offset: usize,
    kind: ReadErrorKind,
}

trait Context<T> {
    fn ctx<S: Into<String>>(self, section: impl FnOnce() -> S) -> Result<T, ReadError>;
}

impl<T> Context<T> for Result<T, Fault> {
    fn ctx<S: Into<String>>(self, section: impl FnOnce() -> S) -> Result<T, ReadError> {
        self.map_err(|f| ReadError {
            section: section().into(),
            offset: f.offset,
            kind: f.kind,
        })
    }
}

// Smallest encoded size of each repeated record, used to bound counts before allocating.
const MIN_VERTEX: usize = 4;
const MIN_LINK: usize = 12 + 12 + 4 + 4 + 4;
const MIN_MORPH: usize = 4 + 4;
const MORPH_ENTRY: usize = 32;
const TRSET: usize = 32;
const BONE: usize = 56;
const MIN_MESH: usize = 4 + 4 + 4 + 4 + 4 + 4;
const MIN_FRAME: usize = 8;
const MORPH_AMOUNT: usize = 8;

/// Parse a version-3.1 avatardef file.
///
/// # Errors
/// A [`ReadError`] naming the section and byte offset for a truncated or corrupt file, another
/// version, an out-of-range index, or bytes after the last section.
pub fn read(bytes: &[u8]) -> Result<AvatarDef, ReadError> {
    let mut r = Cursor { buf: bytes, pos: 0 };
    let version_at = r.pos;
    let version = r.str().ctx(|| "header, version")?;
    if version != VERSION {
        return Err(ReadError {
            section: "header, version".into(),
            offset: version_at,
            kind: ReadErrorKind::UnsupportedVersion(version),
        });
    }
    let scale = r.f32().ctx(|| "header, scale")?;
    let vol_min = r.vec3().ctx(|| "header, volMin")?;
    let vol_max = r.vec3().ctx(|| "header, volMax")?;
    let material_rgb = r.vec3().ctx(|| "header, materialRGB")?;
    let skeleton_y_offset = r.f32().ctx(|| "header, skeletonYOffset")?;
    let mesh_count = r.count(MIN_MESH).ctx(|| "header, mesh count")?;
    let mut meshes = Vec::with_capacity(mesh_count);
    for m in 0..mesh_count {
        meshes.push(read_mesh(&mut r, m)?);
    }

    let n = r.count(TRSET).ctx(|| "init pose, count")?;
    let mut init_pose = Vec::with_capacity(n);
    for i in 0..n {
        init_pose.push(r.trset().ctx(|| format!("init pose, entry {i}"))?);
    }

    let n = r.count(BONE).ctx(|| "skeleton, bone count")?;
    let mut skeleton = Vec::with_capacity(n);
    for i in 0..n {
        skeleton.push(read_bone(&mut r).ctx(|| format!("skeleton, bone {i}"))?);
    }

    let ambient = read_ambient(&mut r)?;
    let texture = read_texture(&mut r)?;
    if r.remaining() != 0 {
        return Err(ReadError {
            section: "end of file".into(),
            offset: r.pos,
            kind: ReadErrorKind::TrailingBytes(r.remaining()),
        });
    }
    Ok(AvatarDef {
        version,
        scale,
        vol_min,
        vol_max,
        material_rgb,
        skeleton_y_offset,
        meshes,
        init_pose,
        skeleton,
        ambient,
        texture,
    })
}

fn read_mesh(r: &mut Cursor<'_>, m: usize) -> Result<Mesh, ReadError> {
    let lod_range = r.f32().ctx(|| format!("mesh {m}, lodRange"))?;
    let p = r
        .count(MIN_VERTEX)
        .ctx(|| format!("mesh {m}, point count"))?;
    let mut vertices = Vec::with_capacity(p);
    for v in 0..p {
        vertices.push(read_vertex(r).ctx(|| format!("mesh {m}, vertex {v}, links"))?);
    }

    let s = r.count(2).ctx(|| format!("mesh {m}, strip count"))?;
    let strip_at = r.pos;
    let mut strip = Vec::with_capacity(s);
    for _ in 0..s {
        strip.push(r.u16().ctx(|| format!("mesh {m}, strip"))?);
    }

    let d = r.count(4).ctx(|| format!("mesh {m}, duplicate count"))?;
    let mut dup_source = Vec::with_capacity(d);
    for j in 0..d {
        dup_source.push(r.index(p).ctx(|| format!("mesh {m}, duplicate {j}"))?);
    }
    let gl_vertices = p + d;
    if let Some(k) = strip.iter().position(|&i| usize::from(i) >= gl_vertices) {
        let index = strip.get(k).copied().unwrap_or(0);
        return Err(ReadError {
            section: format!("mesh {m}, strip index {k}"),
            offset: strip_at + 2 * k,
            kind: ReadErrorKind::IndexOutOfRange {
                index: i64::from(index),
                limit: gl_vertices,
            },
        });
    }

    let uv_at = r.pos;
    let t = r.count(8).ctx(|| format!("mesh {m}, uv count"))?;
    if t != gl_vertices {
        return Err(ReadError {
            section: format!("mesh {m}, uv count"),
            offset: uv_at,
            kind: ReadErrorKind::UvCountMismatch {
                found: t,
                expected: gl_vertices,
            },
        });
    }
    let mut uvs = Vec::with_capacity(t);
    for _ in 0..t {
        uvs.push(r.vec2().ctx(|| format!("mesh {m}, uvs"))?);
    }

    let n = r
        .count(MIN_MORPH)
        .ctx(|| format!("mesh {m}, morph count"))?;
    let mut morphs = Vec::with_capacity(n);
    for k in 0..n {
        let name = r.str().ctx(|| format!("mesh {m}, morph {k}, name"))?;
        let e = r
            .count(MORPH_ENTRY)
            .ctx(|| format!("mesh {m}, morph {k} ({name:?}), entry count"))?;
        let mut entries = Vec::with_capacity(e);
        for i in 0..e {
            let entry = (|| {
                Ok(MorphEntry {
                    vertex: r.index(p)?,
                    weight: r.f32()?,
                    offset: r.vec3()?,
                    normal: r.vec3()?,
                })
            })()
            .ctx(|| format!("mesh {m}, morph {k} ({name:?}), entry {i}"))?;
            entries.push(entry);
        }
        morphs.push(Morph { name, entries });
    }
    Ok(Mesh {
        lod_range,
        vertices,
        strip,
        dup_source,
        uvs,
        morphs,
    })
}

fn read_vertex(r: &mut Cursor<'_>) -> Result<Vertex, Fault> {
    let l = r.count(MIN_LINK)?;
    let mut links = Vec::with_capacity(l);
    for _ in 0..l {
        let offset = r.vec3()?;
        links.push(Link {
            bone: String::new(),
            offset,
            normal: Vec3::ZERO,
            weight: 0.0,
            dist: 0.0,
        });
    }
    for link in links.iter_mut() {
        link.normal = r.vec3()?;
    }
    for link in links.iter_mut() {
        link.bone = r.str()?;
    }
    for link in links.iter_mut() {
        link.weight = r.f32()?;
    }
    for link in links.iter_mut() {
        link.dist = r.f32()?;
    }
    Ok(Vertex { links })
}

fn read_bone(r: &mut Cursor<'_>) -> Result<Bone, Fault> {
    Ok(Bone {
        name: r.cc4()?,
        parent: r.cc4()?,
        translation: r.vec3()?,
        rotation: r.quat()?,
        inv_init_rot_x: r.quat()?,
        length: r.f32()?,
    })
}

fn read_ambient(r: &mut Cursor<'_>) -> Result<Ambient, ReadError> {
    let f = r.count(MIN_FRAME).ctx(|| "ambient, frame count")?;
    if f == 0 {
        return Ok(Ambient::default());
    }
    let fps = r.f32().ctx(|| "ambient, fps")?;
    let mut frames = Vec::with_capacity(f);
    for k in 0..f {
        let m = r
            .count(MORPH_AMOUNT)
            .ctx(|| format!("ambient, frame {k}, morph count"))?;
        let mut morphs = Vec::with_capacity(m);
        for i in 0..m {
            let entry = (|| {
                Ok(MorphAmount {
                    morph: r.cc4()?,
                    amount: r.f32()?,
                })
            })()
            .ctx(|| format!("ambient, frame {k}, morph {i}"))?;
            morphs.push(entry);
        }
        let t = r
            .count(TRSET)
            .ctx(|| format!("ambient, frame {k}, bone count"))?;
        let mut bones = Vec::with_capacity(t);
        for i in 0..t {
            bones.push(r.trset().ctx(|| format!("ambient, frame {k}, bone {i}"))?);
        }
        frames.push(AmbientFrame { morphs, bones });
    }
    Ok(Ambient { fps, frames })
}

fn read_texture(r: &mut Cursor<'_>) -> Result<TextureRef, ReadError> {
    let file_name = r.str().ctx(|| "texture, file name")?;
    let mut flags = [false; 12];
    for (i, flag) in flags.iter_mut().enumerate() {
        *flag = r.bool().ctx(|| format!("texture, flag {i}"))?;
    }
    let mut texture = TextureRef {
        file_name,
        flags,
        embedded: None,
    };
    if texture.is_embedded() {
        texture.embedded = Some(if texture.is_png() {
            let n = r.count(1).ctx(|| "texture, embedded PNG size")?;
            EmbeddedImage::Png(r.take(n).ctx(|| "texture, embedded PNG")?.to_vec())
        } else {
            EmbeddedImage::JibRaw(
                r.take(r.remaining())
                    .ctx(|| "texture, embedded JIB")?
                    .to_vec(),
            )
        });
    }
    Ok(texture)
}

struct Cursor<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn remaining(&self) -> usize {
        self.buf.len().saturating_sub(self.pos)
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], Fault> {
        let available = self.remaining();
        match self
            .pos
            .checked_add(n)
            .and_then(|end| self.buf.get(self.pos..end))
        {
            Some(s) => {
                self.pos += n;
                Ok(s)
            }
            None => Err(Fault {
                offset: self.pos,
                kind: ReadErrorKind::Truncated {
                    needed: n,
                    available,
                },
            }),
        }
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], Fault> {
        let s = self.take(N)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }

    fn i32(&mut self) -> Result<i32, Fault> {
        Ok(i32::from_le_bytes(self.array()?))
    }

    fn u16(&mut self) -> Result<u16, Fault> {
        Ok(u16::from_le_bytes(self.array()?))
    }

    fn f32(&mut self) -> Result<f32, Fault> {
        Ok(f32::from_le_bytes(self.array()?))
    }

    fn bool(&mut self) -> Result<bool, Fault> {
        let at = self.pos;
        match self.array::<1>()? {
            [0] => Ok(false),
            [1] => Ok(true),
            [b] => Err(Fault {
                offset: at,
                kind: ReadErrorKind::BadBool(b),
            }),
        }
    }

    /// A count whose `min_record`-byte records must fit in the rest of the file.
    fn count(&mut self, min_record: usize) -> Result<usize, Fault> {
        let at = self.pos;
        let n = self.i32()?;
        let count = usize::try_from(n).map_err(|_| Fault {
            offset: at,
            kind: ReadErrorKind::NegativeCount(n),
        })?;
        let min_bytes = count as u64 * min_record as u64;
        let remaining = self.remaining();
        if min_bytes > remaining as u64 {
            return Err(Fault {
                offset: at,
                kind: ReadErrorKind::CountTooLarge {
                    count,
                    min_bytes,
                    remaining,
                },
            });
        }
        Ok(count)
    }

    /// An `i32` index that must lie in `0..limit`.
    fn index(&mut self, limit: usize) -> Result<u32, Fault> {
        let at = self.pos;
        let v = self.i32()?;
        match u32::try_from(v) {
            Ok(u) if (u as usize) < limit => Ok(u),
            _ => Err(Fault {
                offset: at,
                kind: ReadErrorKind::IndexOutOfRange {
                    index: i64::from(v),
                    limit,
                },
            }),
        }
    }

    fn str(&mut self) -> Result<String, Fault> {
        let n = self.count(1)?;
        // ISO-8859-1: every byte is the code point of the same value.
        Ok(self.take(n)?.iter().map(|&b| char::from(b)).collect())
    }

    fn cc4(&mut self) -> Result<FourCC, Fault> {
        Ok(FourCC(self.array()?))
    }

    fn vec2(&mut self) -> Result<Vec2, Fault> {
        Ok(Vec2::new(self.f32()?, self.f32()?))
    }

    fn vec3(&mut self) -> Result<Vec3, Fault> {
        Ok(Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }

    fn quat(&mut self) -> Result<Quat, Fault> {
        Ok(Quat::from_xyzw(
            self.f32()?,
            self.f32()?,
            self.f32()?,
            self.f32()?,
        ))
    }

    fn trset(&mut self) -> Result<TrSet, Fault> {
        Ok(TrSet {
            bone: self.cc4()?,
            translation: self.vec3()?,
            rotation: self.quat()?,
        })
    }
}
