//! glTF 2.0 binary (`.glb`) export of an avatardef: the skinned mesh in the bind pose, its
//! morph targets, the texture, a skin, and the rig metadata a client needs.
//!
//! # The rig contract (clients and the renderer rely on it)
//!
//! * One node per skeleton bone, named by its 4-character code, in skeleton order; joint index
//!   `i` of the skin (and of `JOINTS_0`) is bone `i` of the avatardef skeleton.
//! * A joint node's `translation` is the bone's offset from its parent in metres — the
//!   avatardef translation × `metres_per_unit`, which with the asd skeleton scale is the CAS
//!   `trans` value. Its `rotation` is the bone's **bind-pose local rotation**, normalised.
//! * The avatardef bind pose uses the same bone frames as `asd.xml` and CAS: each bone runs
//!   along its local +X, `ROOT` is ~+90° about Z (turning the spine's +X into world +Y), and
//!   frames compose as `Rw = Rw(parent)·R`, `Tw = Tw(parent) + Rw(parent)⊗T`. Checked on anna
//!   against the first frame of `cas-anna/0.cas.json.gz`: every bone Animgen leaves unmoved
//!   (ROOT, SPI1, NEC1, clavicles, metacarpals, legs, end markers) has a CAS `rot` equal to the
//!   avatardef bind rotation (0.0° apart), and all CAS `trans` equal the avatardef translations
//!   × asd scale to 1e-5 m. Only the *values* of the moved bones differ, since the bind pose,
//!   asd.xml's reference pose and the animated pose are different poses of the same rig. Hence a
//!   CAS/clip `rot` is a full local rotation that can be written into a node's `rotation` as it
//!   is, and the skin (inverse bind matrices from this bind pose) deforms the mesh correctly.
//! * Scene `extras.signcast`: `bones` (names), `parents` (index or −1), `morphs` (names, the
//!   morph target order), `metres_per_unit`. The mesh's `extras.targetNames` repeats the
//!   morph names (the convention three.js reads).
//!
//! * Skinning semantics: glTF blends one bind position per vertex (`Σ wᵢ·Mᵢ·IBMᵢ·p`), as the
//!   JASigning WebGL client does; the Java player blends each link's own bone-local offset
//!   (§8.1), and in the reference files those per-link bind positions disagree by up to
//!   87–223 mm per avatar (robotboy 0; median 0). Both agree exactly in the bind pose. Measured on
//!   anna in a mid-sign CAS frame (`cas-anna/0`), the difference is at most 7 mm (p99 4.3 mm,
//!   at the shoulder/clavicle blend). Clients that need the Java result must skin per link.
//!
//! Geometry: positions and normals in metres in the bind pose (arp-format §8.1), seam
//! duplicates as real vertices, UVs flipped to glTF's top-left origin, the ≤ 4 strongest links
//! (same bone merged, zero weights dropped) renormalised, triangles from the strip with
//! degenerates removed and counter-clockwise winding. Morph targets carry POSITION and NORMAL
//! deltas (the rest-pose form of §8.2), stored as sparse accessors.

use crate::avatardef::{AvatarDef, Mesh, TextureRef};
use crate::skinning::{self, Rigid, UnknownBone};
use glam::{Mat4, Vec3};
use serde_json::{Value, json};
use std::collections::BTreeMap;

/// Export settings.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// Metres per internal unit; the loader passes asd.xml's `skeleton@scale`. `None` uses
    /// `1.8 / (volMax.y − volMin.y)` (arp-format §2), or 1.0 when that is not positive.
    pub metres_per_unit: Option<f32>,
    /// Name of the mesh and its node (e.g. the avatar's name).
    pub name: String,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            metres_per_unit: None,
            name: "avatar".into(),
        }
    }
}

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The definition has no mesh.
    #[error("the avatardef has no mesh to export")]
    NoMesh,
    /// The definition has no bones.
    #[error("the avatardef has no skeleton")]
    NoSkeleton,
    /// More bones than `JOINTS_0` can index.
    #[error("{0} bones: more than 65,536 cannot be exported")]
    TooManyBones(usize),
    /// A link names a bone that is not in the skeleton.
    #[error(transparent)]
    UnknownBone(#[from] UnknownBone),
    /// A vertex's skinned position is not finite.
    #[error("vertex {0}: position is not finite (NaN or infinite values in the file)")]
    NonFinite(usize),
    /// A vertex has no link with positive weight.
    #[error("vertex {0}: no link with a positive weight")]
    NoWeight(usize),
    /// The texture bytes are not a PNG file.
    #[error("texture is not a PNG file (bad signature)")]
    TextureNotPng,
    /// The binary chunk would exceed glTF's 32-bit sizes.
    #[error("export too large for a .glb ({0} bytes)")]
    TooLarge(usize),
}

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];

/// Export mesh 0 of `def` (the one the players draw) with its skeleton and morphs as a `.glb`.
/// `texture_png`, when given, is embedded as the base colour texture.
///
/// # Errors
/// [`ExportError`] for a definition without mesh or skeleton, a link to an unknown bone,
/// non-finite geometry, a vertex without weight, or a texture that is not a PNG.
pub fn to_glb(
    def: &AvatarDef,
    texture_png: Option<&[u8]>,
    opts: &ExportOptions,
) -> Result<Vec<u8>, ExportError> {
    let mesh = def.meshes.first().ok_or(ExportError::NoMesh)?;
    if def.skeleton.is_empty() {
        return Err(ExportError::NoSkeleton);
    }
    if def.skeleton.len() > usize::from(u16::MAX) + 1 {
        return Err(ExportError::TooManyBones(def.skeleton.len()));
    }
    if let Some(png) = texture_png
        && !png.starts_with(&PNG_SIGNATURE)
    {
        return Err(ExportError::TextureNotPng);
    }
    let s = metres_per_unit(def, opts);

    // Bind pose from normalised rotations, so that node TRS, inverse bind matrices and
    // vertex positions agree exactly within the file. Skinning runs in file units; scaling all
    // local translations by `s` scales world translations by `s` too.
    let locals_units: Vec<Rigid> = def
        .skeleton
        .iter()
        .map(|b| Rigid {
            rotation: b.rotation.normalize(),
            translation: b.translation,
        })
        .collect();
    let parents = def.parent_indices();
    let world_units = skinning::world_transforms(&locals_units, &parents);
    let lookup = skinning::bone_lookup(def);
    let skinned = skinning::skin(mesh, &lookup, &world_units)?;
    let positions: Vec<Vec3> = skinned.positions.iter().map(|p| *p * s).collect();
    let locals: Vec<Rigid> = locals_units
        .iter()
        .map(|l| Rigid {
            rotation: l.rotation,
            translation: l.translation * s,
        })
        .collect();
    let world: Vec<Rigid> = world_units
        .iter()
        .map(|w| Rigid {
            rotation: w.rotation,
            translation: w.translation * s,
        })
        .collect();
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(ExportError::NonFinite(i));
    }
    let triangles = mesh.triangles();
    let normals = repair_normals(&positions, &skinned.normals, &triangles);
    let flipped = def.texture.flags[TextureRef::FLAG_FLIPPED];
    let uvs: Vec<[f32; 2]> = mesh
        .uvs
        .iter()
        .map(|uv| [uv.x, if flipped { uv.y } else { 1.0 - uv.y }])
        .collect();
    let (joints, weights) = joints_and_weights(mesh, &lookup)?;

    let mut bin = Bin::default();
    let mut accessors: Vec<Value> = Vec::new();
    let mut views: Vec<Value> = Vec::new();
    let gl_count = positions.len();

    let (pmin, pmax) = bounds(&positions);
    let pos_acc = bin.accessor_vec3(
        &mut views,
        &mut accessors,
        &positions,
        Some(ARRAY_BUFFER),
        Some((pmin, pmax)),
    );
    let nrm_acc = bin.accessor_vec3(
        &mut views,
        &mut accessors,
        &normals,
        Some(ARRAY_BUFFER),
        None,
    );
    let uv_view = bin.view(
        &mut views,
        &f32_bytes(uvs.iter().flatten().copied()),
        Some(ARRAY_BUFFER),
    );
    let uv_acc = push(
        &mut accessors,
        json!({"bufferView": uv_view, "componentType": FLOAT, "count": gl_count, "type": "VEC2"}),
    );
    let j_view = bin.view(
        &mut views,
        &joints
            .iter()
            .flatten()
            .flat_map(|j| j.to_le_bytes())
            .collect::<Vec<u8>>(),
        Some(ARRAY_BUFFER),
    );
    let j_acc = push(
        &mut accessors,
        json!({"bufferView": j_view, "componentType": UNSIGNED_SHORT, "count": gl_count, "type": "VEC4"}),
    );
    let w_view = bin.view(
        &mut views,
        &f32_bytes(weights.iter().flatten().copied()),
        Some(ARRAY_BUFFER),
    );
    let w_acc = push(
        &mut accessors,
        json!({"bufferView": w_view, "componentType": FLOAT, "count": gl_count, "type": "VEC4"}),
    );

    let use_u32 = gl_count > usize::from(u16::MAX) + 1;
    let index_bytes: Vec<u8> = if use_u32 {
        triangles
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect()
    } else {
        triangles
            .iter()
            .flatten()
            .flat_map(|&i| u16::try_from(i).unwrap_or(u16::MAX).to_le_bytes())
            .collect()
    };
    let i_view = bin.view(&mut views, &index_bytes, Some(ELEMENT_ARRAY_BUFFER));
    let i_acc = push(
        &mut accessors,
        json!({"bufferView": i_view, "componentType": if use_u32 { UNSIGNED_INT } else { UNSIGNED_SHORT },
               "count": triangles.len() * 3, "type": "SCALAR"}),
    );

    // Morph targets: rest-pose form of §8.2, offsets rotated by H = Rw(HEAD)·Rz(−90°).
    let h = skinning::morph_frame(def, &world);
    let copies = gl_copies(mesh);
    let mut targets = Vec::with_capacity(mesh.morphs.len());
    for morph in &mesh.morphs {
        let mut dpos: BTreeMap<u32, Vec3> = BTreeMap::new();
        let mut dnrm: BTreeMap<u32, Vec3> = BTreeMap::new();
        for e in &morph.entries {
            let d = h * e.offset * (s * def.scale);
            let target_normal = h * e.normal;
            for &g in copies
                .get(e.vertex as usize)
                .map(Vec::as_slice)
                .unwrap_or(&[])
            {
                *dpos.entry(g).or_insert(Vec3::ZERO) += d;
                let rest = normals.get(g as usize).copied().unwrap_or(Vec3::ZERO);
                dnrm.insert(g, target_normal - rest);
            }
        }
        if dpos.values().any(|d| !d.is_finite()) || dnrm.values().any(|d| !d.is_finite()) {
            return Err(ExportError::NonFinite(0));
        }
        let p = bin.sparse_vec3(&mut views, &mut accessors, gl_count, &dpos, true);
        let n = bin.sparse_vec3(&mut views, &mut accessors, gl_count, &dnrm, false);
        targets.push(json!({"POSITION": p, "NORMAL": n}));
    }

    let ibm: Vec<f32> = world
        .iter()
        .flat_map(|w| {
            // Inverse of a rigid transform built directly, so the bottom row is exactly 0 0 0 1
            // (the validator rejects a general 4×4 inverse's rounding there).
            let inv = w.rotation.conjugate();
            Mat4::from_rotation_translation(inv, -(inv * w.translation)).to_cols_array()
        })
        .collect();
    let ibm_view = bin.view(&mut views, &f32_bytes(ibm.into_iter()), None);
    let ibm_acc = push(
        &mut accessors,
        json!({"bufferView": ibm_view, "componentType": FLOAT, "count": world.len(), "type": "MAT4"}),
    );

    let mut material = json!({
        "name": format!("{}-skin", opts.name),
        "pbrMetallicRoughness": {"metallicFactor": 0.0, "roughnessFactor": 1.0},
    });
    let mut images = Vec::new();
    if let Some(png) = texture_png {
        let view = bin.view(&mut views, png, None);
        images.push(
            json!({"bufferView": view, "mimeType": "image/png", "name": def.texture.file_name}),
        );
        material["pbrMetallicRoughness"]["baseColorTexture"] = json!({"index": 0});
    } else {
        let c = def.material_rgb;
        material["pbrMetallicRoughness"]["baseColorFactor"] =
            json!([unit(c.x), unit(c.y), unit(c.z), 1.0]);
    }

    // Nodes: 0 = the mesh node (untransformed, as glTF requires of skinned meshes), then one
    // node per bone.
    let bone_node = |i: usize| i + 1;
    let mut nodes = vec![json!({"name": opts.name, "mesh": 0, "skin": 0})];
    let mut roots = Vec::new();
    for (i, (b, l)) in def.skeleton.iter().zip(&locals).enumerate() {
        let children: Vec<usize> = (0..def.skeleton.len())
            .filter(|&c| parents.get(c).copied().flatten() == Some(i) && c > i)
            .map(bone_node)
            .collect();
        let mut node = json!({
            "name": b.name.name(),
            "translation": [f64::from(l.translation.x), f64::from(l.translation.y), f64::from(l.translation.z)],
            "rotation": [f64::from(l.rotation.x), f64::from(l.rotation.y), f64::from(l.rotation.z), f64::from(l.rotation.w)],
        });
        if !children.is_empty() {
            node["children"] = json!(children);
        }
        nodes.push(node);
        if !matches!(parents.get(i).copied().flatten(), Some(p) if p < i) {
            roots.push(bone_node(i));
        }
    }
    let bone_names: Vec<String> = def.skeleton.iter().map(|b| b.name.name()).collect();
    let parent_list: Vec<i64> = parents.iter().map(|p| p.map_or(-1, |p| p as i64)).collect();
    let morph_names: Vec<&str> = mesh.morphs.iter().map(|m| m.name.as_str()).collect();
    let mut scene_nodes = vec![0];
    scene_nodes.extend(&roots);

    let mut primitive = json!({
        "attributes": {"POSITION": pos_acc, "NORMAL": nrm_acc, "TEXCOORD_0": uv_acc, "JOINTS_0": j_acc, "WEIGHTS_0": w_acc},
        "indices": i_acc,
        "material": 0,
        "mode": 4,
    });
    let mut gl_mesh = json!({"name": opts.name, "primitives": []});
    if !targets.is_empty() {
        primitive["targets"] = json!(targets);
        gl_mesh["weights"] = json!(vec![0.0; targets.len()]);
        gl_mesh["extras"] = json!({"targetNames": morph_names});
    }
    gl_mesh["primitives"] = json!([primitive]);

    let bin_len = bin.data.len();
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": concat!("signcast-avatar ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{
            "name": opts.name,
            "nodes": scene_nodes,
            "extras": {"signcast": {
                "bones": bone_names,
                "parents": parent_list,
                "morphs": morph_names,
                "metres_per_unit": f64::from(s),
            }},
        }],
        "nodes": nodes,
        "meshes": [gl_mesh],
        "skins": [{"joints": (0..def.skeleton.len()).map(bone_node).collect::<Vec<_>>(),
                   "inverseBindMatrices": ibm_acc, "skeleton": roots.first().copied().unwrap_or(1)}],
        "materials": [material],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin_len}],
    });
    if !images.is_empty() {
        doc["images"] = json!(images);
        doc["samplers"] =
            json!([{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}]);
        doc["textures"] = json!([{"source": 0, "sampler": 0}]);
    }
    glb(&doc, bin.data)
}

/// Metres per internal unit from the options or the reference volume.
pub fn metres_per_unit(def: &AvatarDef, opts: &ExportOptions) -> f32 {
    match opts.metres_per_unit {
        Some(s) if s.is_finite() && s > 0.0 => s,
        _ => {
            let u = def.units_per_metre();
            if u.is_finite() && u > 0.0 {
                1.0 / u
            } else {
                1.0
            }
        }
    }
}

/// Unit normals: a zero normal (two samples have one) is replaced by the area-weighted normal of
/// its triangles, or +Y when it has none.
fn repair_normals(positions: &[Vec3], normals: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut out: Vec<Vec3> = normals.to_vec();
    if out.iter().all(|n| n.is_normalized()) {
        return out;
    }
    let mut face = vec![Vec3::ZERO; positions.len()];
    for t in triangles {
        let p = |i: u32| positions.get(i as usize).copied().unwrap_or(Vec3::ZERO);
        let n = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        for &i in t {
            if let Some(f) = face.get_mut(i as usize) {
                *f += n;
            }
        }
    }
    for (n, f) in out.iter_mut().zip(face) {
        if !n.is_normalized() {
            *n = f.try_normalize().unwrap_or(Vec3::Y);
        }
    }
    out
}

/// JOINTS_0 and WEIGHTS_0 values, one per GL vertex.
type SkinAttributes = (Vec<[u16; 4]>, Vec<[f32; 4]>);

/// JOINTS_0 / WEIGHTS_0 per GL vertex: the ≤ 4 strongest links (a bone appearing twice is
/// merged, zero weights dropped), renormalised to sum 1; unused slots are joint 0, weight 0.
fn joints_and_weights(
    mesh: &Mesh,
    lookup: &std::collections::HashMap<crate::avatardef::FourCC, usize>,
) -> Result<SkinAttributes, ExportError> {
    let n = mesh.vertices.len() + mesh.dup_source.len();
    let mut joints = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for (vi, v) in mesh.vertices.iter().enumerate() {
        let mut merged: Vec<(u16, f32)> = Vec::with_capacity(v.links.len());
        for (li, l) in v.links.iter().enumerate() {
            let bone = lookup
                .get(&crate::avatardef::FourCC::from_name(&l.bone))
                .copied()
                .ok_or_else(|| UnknownBone {
                    vertex: vi,
                    link: li,
                    bone: l.bone.clone(),
                })?;
            let j = u16::try_from(bone).map_err(|_| ExportError::TooManyBones(bone + 1))?;
            if l.weight.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            match merged.iter_mut().find(|(b, _)| *b == j) {
                Some((_, w)) => *w += l.weight,
                None => merged.push((j, l.weight)),
            }
        }
        merged.sort_by(|a, b| b.1.total_cmp(&a.1));
        merged.truncate(4);
        let total: f32 = merged.iter().map(|(_, w)| w).sum();
        if merged.is_empty()
            || total.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
            || !total.is_finite()
        {
            return Err(ExportError::NoWeight(vi));
        }
        let (mut js, mut ws) = ([0u16; 4], [0f32; 4]);
        for (k, (j, w)) in merged.iter().enumerate() {
            if let (Some(js), Some(ws)) = (js.get_mut(k), ws.get_mut(k)) {
                *js = *j;
                *ws = *w / total;
            }
        }
        // Put the rounding error on the strongest weight so the sum is 1 in f32.
        let rest: f32 = ws.iter().skip(1).sum();
        ws[0] = 1.0 - rest;
        joints.push(js);
        weights.push(ws);
    }
    for &src in &mesh.dup_source {
        let i = src as usize;
        joints.push(joints.get(i).copied().unwrap_or([0; 4]));
        weights.push(weights.get(i).copied().unwrap_or([1.0, 0.0, 0.0, 0.0]));
    }
    Ok((joints, weights))
}

/// For each point, its GL vertices: itself and its seam duplicates.
fn gl_copies(mesh: &Mesh) -> Vec<Vec<u32>> {
    let p = mesh.vertices.len();
    let mut copies: Vec<Vec<u32>> = (0..p as u32).map(|i| vec![i]).collect();
    for (j, &src) in mesh.dup_source.iter().enumerate() {
        if let Some(c) = copies.get_mut(src as usize) {
            c.push((p + j) as u32);
        }
    }
    copies
}

fn bounds(v: &[Vec3]) -> (Vec3, Vec3) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for p in v {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if v.is_empty() {
        (Vec3::ZERO, Vec3::ZERO)
    } else {
        (lo, hi)
    }
}

fn unit(x: f32) -> f64 {
    f64::from(if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        1.0
    })
}

/// A JSON array of f32 values written as their exact f64 values, so that the validator's
/// min/max comparison with the binary data is exact.
fn vec3_json(v: Vec3) -> Value {
    json!([f64::from(v.x), f64::from(v.y), f64::from(v.z)])
}

fn f32_bytes(values: impl Iterator<Item = f32>) -> Vec<u8> {
    values.flat_map(f32::to_le_bytes).collect()
}

fn push(list: &mut Vec<Value>, v: Value) -> usize {
    list.push(v);
    list.len() - 1
}

/// The binary chunk being built, with 4-byte aligned buffer views.
#[derive(Default)]
struct Bin {
    data: Vec<u8>,
}

impl Bin {
    fn view(&mut self, views: &mut Vec<Value>, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.data.len().is_multiple_of(4) {
            self.data.push(0);
        }
        let offset = self.data.len();
        self.data.extend_from_slice(bytes);
        let mut v = json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        push(views, v)
    }

    fn accessor_vec3(
        &mut self,
        views: &mut Vec<Value>,
        accessors: &mut Vec<Value>,
        values: &[Vec3],
        target: Option<u32>,
        min_max: Option<(Vec3, Vec3)>,
    ) -> usize {
        let view = self.view(
            views,
            &f32_bytes(values.iter().flat_map(|v| v.to_array())),
            target,
        );
        let mut a = json!({"bufferView": view, "componentType": FLOAT, "count": values.len(), "type": "VEC3"});
        if let Some((lo, hi)) = min_max {
            a["min"] = vec3_json(lo);
            a["max"] = vec3_json(hi);
        }
        push(accessors, a)
    }

    /// A VEC3 accessor of `count` elements, zero except at the keys of `values` (a sparse
    /// accessor; an all-zero one when `values` is empty).
    fn sparse_vec3(
        &mut self,
        views: &mut Vec<Value>,
        accessors: &mut Vec<Value>,
        count: usize,
        values: &BTreeMap<u32, Vec3>,
        with_bounds: bool,
    ) -> usize {
        let mut a = json!({"componentType": FLOAT, "count": count, "type": "VEC3"});
        if !values.is_empty() {
            let idx: Vec<u8> = values.keys().flat_map(|k| k.to_le_bytes()).collect();
            let val = f32_bytes(values.values().flat_map(|v| v.to_array()));
            let iv = self.view(views, &idx, None);
            let vv = self.view(views, &val, None);
            a["sparse"] = json!({"count": values.len(), "indices": {"bufferView": iv, "componentType": UNSIGNED_INT},
                                 "values": {"bufferView": vv}});
        }
        if with_bounds {
            let dense: Vec<Vec3> = values.values().copied().collect();
            let (mut lo, mut hi) = bounds(&dense);
            if values.len() < count || values.is_empty() {
                lo = lo.min(Vec3::ZERO);
                hi = hi.max(Vec3::ZERO);
            }
            a["min"] = vec3_json(lo);
            a["max"] = vec3_json(hi);
        }
        push(accessors, a)
    }
}

/// Assemble a GLB container: 12-byte header, JSON chunk (space padded), BIN chunk (zero padded).
fn glb(doc: &Value, mut bin: Vec<u8>) -> Result<Vec<u8>, ExportError> {
    let mut json_bytes = serde_json::to_vec(doc).map_err(|_| ExportError::TooLarge(0))?;
    while !json_bytes.len().is_multiple_of(4) {
        json_bytes.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json_bytes.len() + 8 + bin.len();
    let len32 = |n: usize| u32::try_from(n).map_err(|_| ExportError::TooLarge(total));
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&len32(total)?.to_le_bytes());
    out.extend_from_slice(&len32(json_bytes.len())?.to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json_bytes);
    out.extend_from_slice(&len32(bin.len())?.to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::avatardef::{Bone, FourCC, Link, Morph, MorphEntry, Vertex};
    use glam::{Quat, Vec2, Vec4};

    fn def() -> AvatarDef {
        let link = |bone: &str, x: f32, y: f32, w: f32| Link {
            bone: bone.into(),
            offset: Vec3::new(x, y, 0.3),
            normal: Vec3::new(0.0, 0.6, 0.8),
            weight: w,
            dist: x.max(0.0),
        };
        let bone = |name: &str, parent: &str, t: Vec3, r: Quat| Bone {
            name: FourCC::from_name(name),
            parent: FourCC::from_name(parent),
            translation: t,
            rotation: r,
            inv_init_rot_x: Quat::IDENTITY,
            length: 2.0,
        };
        let mut d = AvatarDef {
            skeleton: vec![
                bone(
                    "ROOT",
                    "",
                    Vec3::new(0.0, 1.0, 0.0),
                    Quat::from_rotation_z(1.2),
                ),
                bone(
                    "HEAD",
                    "ROOT",
                    Vec3::new(2.0, 0.0, 0.0),
                    Quat::from_rotation_y(0.4),
                ),
                bone(
                    "HAND",
                    "HEAD",
                    Vec3::new(2.0, 0.1, 0.0),
                    Quat::from_rotation_x(0.7),
                ),
            ],
            ..AvatarDef::default()
        };
        // Consistent links (every link's bone-local offset maps to the same bind-pose point):
        // the case in which glTF's blend of one bind position equals the ARP per-link blend in
        // every pose. (The reference avatars are not all like that; see the module docs.)
        let world = skinning::bind_world(&d);
        let vertices = (0..6)
            .map(|i| {
                let p = Vec3::new((i % 2) as f32, 1.0 + (i / 2) as f32, 0.3);
                let local = |b: usize| world[b].rotation.inverse() * (p - world[b].translation);
                let mut v = Vertex {
                    links: vec![
                        link("ROOT", 0.0, 0.0, 0.5),
                        link("HEAD", 0.0, 0.0, 0.25),
                        link("HAND", 0.0, 0.0, 0.25),
                    ],
                };
                for (b, l) in v.links.iter_mut().enumerate() {
                    l.offset = local(b);
                    l.normal = world[b].rotation.inverse() * Vec3::new(0.0, 0.6, 0.8);
                }
                v
            })
            .collect();
        d.meshes = vec![Mesh {
            lod_range: 0.0,
            vertices,
            strip: vec![0, 1, 2, 3, 4, 6],
            dup_source: vec![5],
            uvs: (0..7).map(|i| Vec2::new(0.1 * i as f32, 0.25)).collect(),
            morphs: vec![Morph {
                name: "jawd".into(),
                entries: vec![MorphEntry {
                    vertex: 5,
                    weight: 1.0,
                    offset: Vec3::new(0.0, -0.5, 0.0),
                    normal: Vec3::Y,
                }],
            }],
        }];
        d
    }

    struct Glb {
        json: Value,
        bin: Vec<u8>,
    }

    fn parse(glb: &[u8]) -> Glb {
        assert_eq!(&glb[0..4], b"glTF");
        let total = u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize;
        assert_eq!(total, glb.len());
        let jlen = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
        let json = serde_json::from_slice(&glb[20..20 + jlen]).unwrap();
        let bin = glb[20 + jlen + 8..].to_vec();
        Glb { json, bin }
    }

    impl Glb {
        /// Dense float accessor values.
        fn floats(&self, acc: &Value) -> Vec<f32> {
            let a = &self.json["accessors"][acc.as_u64().unwrap() as usize];
            let v = &self.json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
            let off = v["byteOffset"].as_u64().unwrap() as usize;
            let len = v["byteLength"].as_u64().unwrap() as usize;
            self.bin[off..off + len]
                .chunks(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                .collect()
        }
        fn u16s(&self, acc: &Value) -> Vec<u16> {
            let a = &self.json["accessors"][acc.as_u64().unwrap() as usize];
            let v = &self.json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
            let off = v["byteOffset"].as_u64().unwrap() as usize;
            let len = v["byteLength"].as_u64().unwrap() as usize;
            self.bin[off..off + len]
                .chunks(2)
                .map(|c| u16::from_le_bytes(c.try_into().unwrap()))
                .collect()
        }
        fn node_local(&self, node: usize) -> Mat4 {
            let n = &self.json["nodes"][node];
            let f = |k: &str| -> Vec<f32> {
                n[k].as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap() as f32)
                    .collect()
            };
            let (t, r) = (f("translation"), f("rotation"));
            Mat4::from_rotation_translation(
                Quat::from_xyzw(r[0], r[1], r[2], r[3]),
                Vec3::new(t[0], t[1], t[2]),
            )
        }
    }

    /// glTF skinning of every vertex with node local matrices `local` (index = node).
    fn gltf_skin(g: &Glb, local: &[Mat4]) -> Vec<Vec3> {
        let prim = &g.json["meshes"][0]["primitives"][0];
        let pos = g.floats(&prim["attributes"]["POSITION"]);
        let joints = g.u16s(&prim["attributes"]["JOINTS_0"]);
        let weights = g.floats(&prim["attributes"]["WEIGHTS_0"]);
        let ibm = g.floats(&g.json["skins"][0]["inverseBindMatrices"]);
        let skin_joints: Vec<usize> = g.json["skins"][0]["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_u64().unwrap() as usize)
            .collect();
        // World matrices of nodes from the hierarchy (parents listed before children here).
        let mut world = local.to_vec();
        for (i, n) in g.json["nodes"].as_array().unwrap().iter().enumerate() {
            if let Some(ch) = n["children"].as_array() {
                for c in ch {
                    let c = c.as_u64().unwrap() as usize;
                    world[c] = world[i] * local[c];
                }
            }
        }
        (0..pos.len() / 3)
            .map(|v| {
                let p = Vec4::new(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0);
                let mut out = Vec4::ZERO;
                for k in 0..4 {
                    let j = joints[4 * v + k] as usize;
                    let m =
                        world[skin_joints[j]] * Mat4::from_cols_slice(&ibm[16 * j..16 * j + 16]);
                    out += weights[4 * v + k] * (m * p);
                }
                out.truncate()
            })
            .collect()
    }

    #[test]
    fn joint_nodes_follow_the_rig_contract() {
        let d = def();
        let s = 0.05;
        let g = parse(
            &to_glb(
                &d,
                None,
                &ExportOptions {
                    metres_per_unit: Some(s),
                    name: "t".into(),
                },
            )
            .unwrap(),
        );
        for (i, b) in d.skeleton.iter().enumerate() {
            let n = &g.json["nodes"][i + 1];
            assert_eq!(n["name"], b.name.name());
            let t = n["translation"].as_array().unwrap();
            assert!((t[0].as_f64().unwrap() as f32 - b.translation.x * s).abs() < 1e-7);
            assert!((t[1].as_f64().unwrap() as f32 - b.translation.y * s).abs() < 1e-7);
            let r = n["rotation"].as_array().unwrap();
            assert!((r[3].as_f64().unwrap() as f32 - b.rotation.w).abs() < 1e-6);
        }
        let extras = &g.json["scenes"][0]["extras"]["signcast"];
        assert_eq!(extras["bones"], json!(["ROOT", "HEAD", "HAND"]));
        assert_eq!(extras["parents"], json!([-1, 0, 1]));
        assert_eq!(extras["morphs"], json!(["jawd"]));
        assert_eq!(
            g.json["meshes"][0]["extras"]["targetNames"],
            json!(["jawd"])
        );
    }

    #[test]
    fn posing_nodes_matches_arp_skinning_of_the_same_pose() {
        let d = def();
        let s = 0.05;
        let g = parse(
            &to_glb(
                &d,
                None,
                &ExportOptions {
                    metres_per_unit: Some(s),
                    name: "t".into(),
                },
            )
            .unwrap(),
        );
        let bind: Vec<Mat4> = (0..4)
            .map(|n| {
                if n == 0 {
                    Mat4::IDENTITY
                } else {
                    g.node_local(n)
                }
            })
            .collect();
        let prim = &g.json["meshes"][0]["primitives"][0];
        let pos = g.floats(&prim["attributes"]["POSITION"]);
        // Bind pose: the skin leaves every vertex where it is.
        for (v, p) in gltf_skin(&g, &bind).iter().enumerate() {
            assert!(
                (*p - Vec3::from_slice(&pos[3 * v..3 * v + 3])).length() < 1e-5,
                "vertex {v}"
            );
        }
        // A new local rotation on HEAD, written into the node as a CAS `rot` would be, gives
        // the arp-format §8.1 result for the same local rotations.
        let new_rot = Quat::from_rotation_x(-0.9) * Quat::from_rotation_z(0.3);
        let mut posed = bind.clone();
        posed[2] = Mat4::from_rotation_translation(new_rot, d.skeleton[1].translation * s);
        let gl = gltf_skin(&g, &posed);
        let mut locals = skinning::bind_locals(&d);
        locals[1].rotation = new_rot;
        let world = skinning::world_transforms(&locals, &d.parent_indices());
        let arp = skinning::skin(&d.meshes[0], &skinning::bone_lookup(&d), &world).unwrap();
        for (v, (a, b)) in gl.iter().zip(&arp.positions).enumerate() {
            assert!(
                (*a - *b * s).length() < 1e-5,
                "vertex {v}: glTF {a} vs ARP {}",
                *b * s
            );
        }
    }

    #[test]
    fn uvs_flip_and_duplicates_are_real_vertices_with_morphs() {
        let d = def();
        let g = parse(&to_glb(&d, None, &ExportOptions::default()).unwrap());
        let prim = &g.json["meshes"][0]["primitives"][0];
        let uv = g.floats(&prim["attributes"]["TEXCOORD_0"]);
        assert_eq!(uv.len(), 14);
        assert!(
            (uv[1] - 0.75).abs() < 1e-7,
            "v = 0.25 in GL is 0.75 from the top"
        );
        let pos = g.floats(&prim["attributes"]["POSITION"]);
        assert_eq!(&pos[15..18], &pos[18..21], "duplicate 6 copies point 5");
        // Morph on point 5 moves GL vertices 5 and 6 (its duplicate) in the sparse accessor.
        let target =
            &g.json["accessors"][prim["targets"][0]["POSITION"].as_u64().unwrap() as usize];
        assert_eq!(target["sparse"]["count"], 2);
        // Strip 0 1 2 3 4 6 → 4 triangles, odd ones flipped; all indices < 7.
        let idx = g.u16s(&prim["indices"]);
        assert_eq!(idx, vec![0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 6]);
    }

    #[test]
    fn weights_merge_repeated_bones_and_sum_to_one() {
        let mut d = def();
        d.meshes[0].vertices[0].links[2].bone = "ROOT".into();
        d.meshes[0].vertices[1].links[1].weight = 0.0;
        d.meshes[0].vertices[1].links[0].weight = 0.75;
        let (j, w) = joints_and_weights(&d.meshes[0], &skinning::bone_lookup(&d)).unwrap();
        assert_eq!((j[0], w[0]), ([0, 1, 0, 0], [0.75, 0.25, 0.0, 0.0]));
        assert_eq!(j[1][..2], [0, 2]);
        assert!((w[1].iter().sum::<f32>() - 1.0).abs() < 1e-7);
        d.meshes[0].vertices[2]
            .links
            .iter_mut()
            .for_each(|l| l.weight = 0.0);
        assert!(matches!(
            joints_and_weights(&d.meshes[0], &skinning::bone_lookup(&d)),
            Err(ExportError::NoWeight(2))
        ));
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(matches!(
            to_glb(&AvatarDef::default(), None, &ExportOptions::default()),
            Err(ExportError::NoMesh)
        ));
        assert!(matches!(
            to_glb(&def(), Some(b"GIF89a"), &ExportOptions::default()),
            Err(ExportError::TextureNotPng)
        ));
        let mut d = def();
        d.meshes[0].vertices[0].links[0].offset.x = f32::NAN;
        assert!(matches!(
            to_glb(&d, None, &ExportOptions::default()),
            Err(ExportError::NonFinite(0))
        ));
    }
}
