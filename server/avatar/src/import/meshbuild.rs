//! The avatardef model of an imported avatar: skeleton in internal units, one mesh with
//! per-link bone-local offsets (arp-format §8.1), one triangle strip, seam duplicates, morphs
//! in the head morph frame (§8.2).

use std::collections::HashMap;

use glam::{Quat, Vec2, Vec3};

use super::ImportError;
use super::rig::Rig;
use super::source::Source;
use crate::avatardef::{
    Ambient, AvatarDef, Bone, FourCC, Link, Mesh, Morph, MorphEntry, TextureRef, TrSet, Vertex,
};

/// Internal units per metre of imported avatars (1 unit = 1 cm); asd `skeleton@scale` is the
/// inverse.
pub const UNITS_PER_METRE: f32 = 100.0;

/// Which part of the figure a triangle belongs to (sites look for different parts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// Skin and everything else.
    Body,
    /// Eyeballs.
    Eyes,
    /// Teeth.
    Teeth,
    /// Tongue.
    Tongue,
}

impl Part {
    fn of_mesh(name: &str) -> Part {
        let n = name.to_ascii_lowercase();
        if n.contains("eye") && !n.contains("brow") && !n.contains("lash") {
            Part::Eyes
        } else if n.contains("teeth") || n.contains("tooth") {
            Part::Teeth
        } else if n.contains("tongue") {
            Part::Tongue
        } else {
            Part::Body
        }
    }
}

/// The rest-pose surface, in metres relative to ROOT: one position per point, triangles over
/// points with their part.
#[derive(Debug, Clone, Default)]
pub struct Surface {
    /// Point positions.
    pub points: Vec<Vec3>,
    /// Triangles (point indices) and their part.
    pub triangles: Vec<([u32; 3], Part)>,
}

/// The model, the surface it skins to at rest, and the morphs kept (ARP name, source name).
#[derive(Debug, Clone)]
pub struct Built {
    /// The avatardef model.
    pub def: AvatarDef,
    /// Rest surface.
    pub surface: Surface,
    /// Morphs kept: (ARP name, source target name).
    pub morphs: Vec<(String, String)>,
    /// Source targets dropped (no ARP name).
    pub dropped_morphs: Vec<String>,
}

fn inv_twist(q: Quat) -> Quat {
    let t = Quat::from_xyzw(-q.x, 0.0, 0.0, q.w);
    if t.length_squared() < 1e-12 {
        Quat::IDENTITY
    } else {
        t.normalize()
    }
}

/// One triangle strip over `triangles`: each triangle starts at an even position (so it keeps
/// its counter-clockwise winding), joined to the previous one by repeated indices, which make
/// only degenerate triangles.
pub fn strip_from_triangles(triangles: &[[u16; 3]]) -> Vec<u16> {
    let mut s: Vec<u16> = Vec::with_capacity(triangles.len() * 6);
    for &[a, b, c] in triangles {
        if let Some(&last) = s.last() {
            s.push(last);
            s.push(a);
            if s.len() % 2 == 1 {
                s.push(a);
            }
        }
        s.extend_from_slice(&[a, b, c]);
    }
    s
}

/// Builds the avatardef from the source and the rig.
pub fn build(
    source: &Source,
    rig: &Rig,
    texture_file: &str,
    morph_name: impl Fn(&str) -> Option<String>,
) -> Result<Built, ImportError> {
    let u = UNITS_PER_METRE;
    // Skeleton.
    let mut skeleton = Vec::with_capacity(rig.bones.len());
    let mut init_pose = Vec::with_capacity(rig.bones.len());
    for b in &rig.bones {
        let (pr, pp) = b
            .parent
            .and_then(|p| rig.bones.get(p))
            .map_or((Quat::IDENTITY, Vec3::ZERO), |p| (p.rotation, p.position));
        let local_rot = (pr.inverse() * b.rotation).normalize();
        let local_t = pr.inverse() * (b.position - pp) * u;
        let name = FourCC::from_name(&b.name);
        let parent = b
            .parent
            .and_then(|p| rig.bones.get(p))
            .map_or(FourCC::NONE, |p| FourCC::from_name(&p.name));
        skeleton.push(Bone {
            name,
            parent,
            translation: local_t,
            rotation: local_rot,
            inv_init_rot_x: inv_twist(local_rot),
            length: b.length * u,
        });
        init_pose.push(TrSet {
            bone: name,
            translation: local_t,
            rotation: local_rot,
        });
    }

    // Merge all primitives into one vertex list, welding copies that differ only in UV (seams)
    // into points + duplicates.
    struct GlVertex {
        pos: Vec3,
        normal: Vec3,
        uv: Vec2,
        links: Vec<(usize, f32)>,
    }
    let head = rig.index("HEAD").unwrap_or(0);
    let mut gl: Vec<GlVertex> = Vec::new();
    let mut tris: Vec<([u32; 3], Part)> = Vec::new();
    for prim in &source.primitives {
        let base = gl.len() as u32;
        let part = Part::of_mesh(&prim.mesh);
        for ((pos, normal), (uv, links)) in prim
            .positions
            .iter()
            .zip(&prim.normals)
            .zip(prim.uvs.iter().zip(&prim.links))
        {
            // Links to ARP bones: merged per bone, strongest 4 kept, renormalised.
            let mut merged: Vec<(usize, f32)> = Vec::new();
            for &(node, w) in links {
                let mut bone = rig.node_bone.get(node).copied().unwrap_or(0);
                // Skin (eyelids) follows the head, not the eyeball: the gaze pseudomorphs turn
                // the eye bones and must not drag the lids round with them.
                if part == Part::Body
                    && rig
                        .bones
                        .get(bone)
                        .is_some_and(|b| b.name == "LEYE" || b.name == "REYE")
                {
                    bone = head;
                }
                match merged.iter_mut().find(|(b, _)| *b == bone) {
                    Some(slot) => slot.1 += w,
                    None => merged.push((bone, w)),
                }
            }
            merged.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            merged.truncate(4);
            let total: f32 = merged.iter().map(|x| x.1).sum();
            for x in &mut merged {
                x.1 /= total;
            }
            gl.push(GlVertex {
                pos: *pos - rig.origin,
                normal: *normal,
                uv: Vec2::new(uv.x, 1.0 - uv.y),
                links: merged,
            });
        }
        for t in &prim.triangles {
            tris.push(([base + t[0], base + t[1], base + t[2]], part));
        }
    }
    if gl.len() > 65_536 {
        return Err(ImportError::TooLarge(format!(
            "{} vertices: the avatardef strip indexes at most 65,536",
            gl.len()
        )));
    }
    // Welding key: exact position, normal and links.
    let key = |v: &GlVertex| {
        let mut k: Vec<u32> = vec![
            v.pos.x.to_bits(),
            v.pos.y.to_bits(),
            v.pos.z.to_bits(),
            v.normal.x.to_bits(),
            v.normal.y.to_bits(),
            v.normal.z.to_bits(),
        ];
        for (b, w) in &v.links {
            k.push(*b as u32);
            k.push(w.to_bits());
        }
        k
    };
    let mut point_of_key: HashMap<Vec<u32>, u32> = HashMap::new();
    let mut points: Vec<usize> = Vec::new(); // gl index of each point
    let mut dup_of: Vec<Option<u32>> = Vec::with_capacity(gl.len()); // source point of a dup
    for (i, v) in gl.iter().enumerate() {
        match point_of_key.get(&key(v)) {
            Some(&p) => dup_of.push(Some(p)),
            None => {
                let p = points.len() as u32;
                point_of_key.insert(key(v), p);
                points.push(i);
                dup_of.push(None);
            }
        }
    }
    let p_count = points.len() as u32;
    let mut gl_index = vec![0u32; gl.len()];
    let mut dup_source = Vec::new();
    let mut dup_gl: Vec<usize> = Vec::new();
    let mut next_point = 0u32;
    for (i, d) in dup_of.iter().enumerate() {
        match d {
            None => {
                gl_index[i] = next_point;
                next_point += 1;
            }
            Some(p) => {
                gl_index[i] = p_count + dup_source.len() as u32;
                dup_source.push(*p);
                dup_gl.push(i);
            }
        }
    }
    let point_of_gl = |i: usize| -> u32 { dup_of[i].unwrap_or(gl_index[i]) };

    let vertices: Vec<Vertex> = points
        .iter()
        .map(|&i| {
            let v = &gl[i];
            Vertex {
                links: v
                    .links
                    .iter()
                    .filter_map(|&(b, w)| {
                        let bone = rig.bones.get(b)?;
                        let inv = bone.rotation.inverse();
                        let offset = inv * (v.pos - bone.position) * u;
                        Some(Link {
                            bone: bone.name.clone(),
                            offset,
                            normal: (inv * v.normal).normalize_or(Vec3::X),
                            weight: w,
                            dist: offset.x.max(0.0),
                        })
                    })
                    .collect(),
            }
        })
        .collect();
    let mut uvs: Vec<Vec2> = points.iter().map(|&i| gl[i].uv).collect();
    uvs.extend(dup_gl.iter().map(|&i| gl[i].uv));
    let strip_tris: Vec<[u16; 3]> = tris
        .iter()
        .map(|(t, _)| t.map(|i| gl_index[i as usize] as u16))
        .collect();
    let strip = strip_from_triangles(&strip_tris);

    let surface = Surface {
        points: points.iter().map(|&i| gl[i].pos).collect(),
        triangles: tris
            .iter()
            .map(|(t, part)| (t.map(|i| point_of_gl(i as usize)), *part))
            .collect(),
    };

    // Morphs: gathered by ARP name over all primitives (the first source name for an ARP name
    // wins), point-indexed deltas. The head morph frame Rw(HEAD)·Rz(−90°) is the identity for
    // our HEAD frame, so offsets are world deltas in units.
    let head_frame = rig
        .bone("HEAD")
        .map_or(Quat::IDENTITY, |h| {
            h.rotation * Quat::from_rotation_z(-std::f32::consts::FRAC_PI_2)
        })
        .inverse();
    let mut order: Vec<(String, String)> = Vec::new();
    let mut dropped: Vec<String> = Vec::new();
    // A target already named in ARP style wins over one mapped to the same name (the default
    // avatar has both `jawd` and ARKit's `jawOpen`).
    for native_pass in [true, false] {
        for prim in &source.primitives {
            for (name, _) in &prim.morphs {
                match morph_name(name) {
                    Some(arp) => {
                        if (arp == *name) == native_pass && !order.iter().any(|(a, _)| *a == arp) {
                            order.push((arp, name.clone()));
                        }
                    }
                    None => {
                        if native_pass && !dropped.contains(name) {
                            dropped.push(name.clone());
                        }
                    }
                }
            }
        }
    }
    // Targets that lost to a native one are reported as dropped too.
    for prim in &source.primitives {
        for (name, _) in &prim.morphs {
            if !order.iter().any(|(_, s)| s == name) && !dropped.contains(name) {
                dropped.push(name.clone());
            }
        }
    }
    // Dense per-point deltas for each kept morph.
    let n_points = points.len();
    let rest_normals = vertex_normals(&surface, &surface.points);
    let mut morphs = Vec::new();
    for (arp, src) in &order {
        let mut delta = vec![Vec3::ZERO; n_points];
        let mut base = 0usize;
        for prim in &source.primitives {
            if let Some((_, d)) = prim.morphs.iter().find(|(n, _)| n == src) {
                for (v, dv) in d.iter().enumerate() {
                    let p = point_of_gl(base + v) as usize;
                    if let Some(slot) = delta.get_mut(p) {
                        *slot = *dv;
                    }
                }
            }
            base += prim.positions.len();
        }
        let moved: Vec<Vec3> = surface
            .points
            .iter()
            .zip(&delta)
            .map(|(p, d)| *p + *d)
            .collect();
        let moved_normals = vertex_normals(&surface, &moved);
        let entries: Vec<MorphEntry> = delta
            .iter()
            .enumerate()
            .filter(|(_, d)| d.length() > 1e-6)
            .map(|(p, d)| {
                let authored = gl[points[p]].normal;
                let n = (authored + moved_normals[p] - rest_normals[p]).normalize_or(authored);
                MorphEntry {
                    vertex: p as u32,
                    weight: 1.0,
                    offset: head_frame * *d * u,
                    normal: head_frame * n,
                }
            })
            .collect();
        if !entries.is_empty() {
            morphs.push(Morph {
                name: arp.clone(),
                entries,
            });
        }
    }
    let kept: Vec<(String, String)> = order
        .into_iter()
        .filter(|(a, _)| morphs.iter().any(|m| m.name == *a))
        .collect();

    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for p in &surface.points {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if surface.points.is_empty() {
        return Err(ImportError::Malformed("no skinned triangle mesh".into()));
    }
    let mut flags = [false; 12];
    flags[TextureRef::FLAG_PNG] = true;
    let def = AvatarDef {
        version: crate::avatardef::VERSION.to_string(),
        scale: 1.0,
        vol_min: lo * u,
        vol_max: Vec3::new(
            hi.x * u,
            lo.y * u + AvatarDef::STANDARD_HEIGHT_M * u,
            hi.z * u,
        ),
        material_rgb: Vec3::splat(0.75),
        skeleton_y_offset: 0.0,
        meshes: vec![Mesh {
            lod_range: 0.0,
            vertices,
            strip,
            dup_source,
            uvs,
            morphs,
        }],
        init_pose,
        skeleton,
        ambient: Ambient::default(),
        texture: TextureRef {
            file_name: texture_file.to_string(),
            flags,
            embedded: None,
        },
    };
    Ok(Built {
        def,
        surface,
        morphs: kept,
        dropped_morphs: dropped,
    })
}

/// Area-weighted vertex normals of the surface with the given point positions.
fn vertex_normals(surface: &Surface, points: &[Vec3]) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; points.len()];
    for ([a, b, c], _) in &surface.triangles {
        let (a, b, c) = (*a as usize, *b as usize, *c as usize);
        let (Some(pa), Some(pb), Some(pc)) = (points.get(a), points.get(b), points.get(c)) else {
            continue;
        };
        let f = (*pb - *pa).cross(*pc - *pa);
        for i in [a, b, c] {
            if let Some(slot) = n.get_mut(i) {
                *slot += f;
            }
        }
    }
    n.into_iter().map(|v| v.normalize_or_zero()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Triangles of a strip as the players read it (odd ones flipped, degenerates skipped).
    fn unstrip(s: &[u16]) -> Vec<[u16; 3]> {
        s.windows(3)
            .enumerate()
            .filter(|(_, w)| w[0] != w[1] && w[1] != w[2] && w[0] != w[2])
            .map(|(k, w)| {
                if k % 2 == 0 {
                    [w[0], w[1], w[2]]
                } else {
                    [w[1], w[0], w[2]]
                }
            })
            .collect()
    }

    #[test]
    fn strip_gives_back_exactly_the_triangles_with_their_winding() {
        let tris = [[0u16, 1, 2], [2, 1, 3], [4, 5, 6], [7, 8, 9], [1, 9, 4]];
        let s = strip_from_triangles(&tris);
        assert_eq!(unstrip(&s), tris.to_vec());
    }
}
