//! Writer for version 3.1: the exact inverse of the reader.

use super::model::*;
use glam::{Quat, Vec2, Vec3};

/// Encode `def` as a version-3.1 avatardef file.
///
/// Reproduces a file read by [`super::read`] byte for byte. Counts are written as `i32`
/// (a list longer than `i32::MAX` cannot occur in a file and is clamped); characters above
/// U+00FF in strings become `?` (the format is ISO-8859-1).
pub fn write(def: &AvatarDef) -> Vec<u8> {
    let mut w = Writer {
        out: Vec::with_capacity(estimate(def)),
    };
    w.str(&def.version);
    w.f32(def.scale);
    w.vec3(def.vol_min);
    w.vec3(def.vol_max);
    w.vec3(def.material_rgb);
    w.f32(def.skeleton_y_offset);
    w.count(def.meshes.len());
    for mesh in &def.meshes {
        w.mesh(mesh);
    }
    w.count(def.init_pose.len());
    for tr in &def.init_pose {
        w.trset(tr);
    }
    w.count(def.skeleton.len());
    for b in &def.skeleton {
        w.cc4(b.name);
        w.cc4(b.parent);
        w.vec3(b.translation);
        w.quat(b.rotation);
        w.quat(b.inv_init_rot_x);
        w.f32(b.length);
    }
    w.count(def.ambient.frames.len());
    if !def.ambient.frames.is_empty() {
        w.f32(def.ambient.fps);
        for frame in &def.ambient.frames {
            w.count(frame.morphs.len());
            for m in &frame.morphs {
                w.cc4(m.morph);
                w.f32(m.amount);
            }
            w.count(frame.bones.len());
            for tr in &frame.bones {
                w.trset(tr);
            }
        }
    }
    let t = &def.texture;
    w.str(&t.file_name);
    for &f in &t.flags {
        w.out.push(u8::from(f));
    }
    match &t.embedded {
        Some(EmbeddedImage::Png(bytes)) => {
            w.count(bytes.len());
            w.out.extend_from_slice(bytes);
        }
        Some(EmbeddedImage::JibRaw(bytes)) => w.out.extend_from_slice(bytes),
        None => {}
    }
    w.out
}

/// Rough output size, so that the buffer is allocated once for typical files.
fn estimate(def: &AvatarDef) -> usize {
    let mesh: usize = def
        .meshes
        .iter()
        .map(|m| {
            m.vertices
                .iter()
                .map(|v| 4 + 44 * v.links.len())
                .sum::<usize>()
                + 2 * m.strip.len()
                + 4 * m.dup_source.len()
                + 8 * m.uvs.len()
                + m.morphs
                    .iter()
                    .map(|mo| 12 + 32 * mo.entries.len())
                    .sum::<usize>()
                + 32
        })
        .sum();
    let ambient: usize = def
        .ambient
        .frames
        .iter()
        .map(|f| 8 + 8 * f.morphs.len() + 32 * f.bones.len())
        .sum();
    256 + mesh + 32 * def.init_pose.len() + 56 * def.skeleton.len() + ambient
}

struct Writer {
    out: Vec<u8>,
}

impl Writer {
    fn i32(&mut self, v: i32) {
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    fn count(&mut self, n: usize) {
        self.i32(i32::try_from(n).unwrap_or(i32::MAX));
    }
    fn u32_index(&mut self, v: u32) {
        self.i32(i32::try_from(v).unwrap_or(i32::MAX));
    }
    fn f32(&mut self, v: f32) {
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    fn vec2(&mut self, v: Vec2) {
        self.f32(v.x);
        self.f32(v.y);
    }
    fn vec3(&mut self, v: Vec3) {
        self.f32(v.x);
        self.f32(v.y);
        self.f32(v.z);
    }
    fn quat(&mut self, q: Quat) {
        self.f32(q.x);
        self.f32(q.y);
        self.f32(q.z);
        self.f32(q.w);
    }
    fn cc4(&mut self, c: FourCC) {
        self.out.extend_from_slice(&c.0);
    }
    fn str(&mut self, s: &str) {
        let n = s.chars().count();
        self.count(n);
        self.out.extend(
            s.chars()
                .map(|c| u8::try_from(u32::from(c)).unwrap_or(b'?')),
        );
    }
    fn trset(&mut self, tr: &TrSet) {
        self.cc4(tr.bone);
        self.vec3(tr.translation);
        self.quat(tr.rotation);
    }
    fn mesh(&mut self, m: &Mesh) {
        self.f32(m.lod_range);
        self.count(m.vertices.len());
        for v in &m.vertices {
            self.count(v.links.len());
            for l in &v.links {
                self.vec3(l.offset);
            }
            for l in &v.links {
                self.vec3(l.normal);
            }
            for l in &v.links {
                self.str(&l.bone);
            }
            for l in &v.links {
                self.f32(l.weight);
            }
            for l in &v.links {
                self.f32(l.dist);
            }
        }
        self.count(m.strip.len());
        for &i in &m.strip {
            self.out.extend_from_slice(&i.to_le_bytes());
        }
        self.count(m.dup_source.len());
        for &d in &m.dup_source {
            self.u32_index(d);
        }
        self.count(m.uvs.len());
        for &uv in &m.uvs {
            self.vec2(uv);
        }
        self.count(m.morphs.len());
        for mo in &m.morphs {
            self.str(&mo.name);
            self.count(mo.entries.len());
            for e in &mo.entries {
                self.u32_index(e.vertex);
                self.f32(e.weight);
                self.vec3(e.offset);
                self.vec3(e.normal);
            }
        }
    }
}
