//! CPU skinning of a glTF avatar: linear blend skinning with up to 4 weights per vertex, after
//! morph targets, giving positions and normals per frame.
//!
//! glTF semantics (spec §3.7.3): a vertex is `Σ wᵢ · (world(jointᵢ) · IBMᵢ) · (p + Σ mₖ·Δpₖ)`;
//! the mesh node's own transform is ignored for skinned meshes. Posing replaces a joint node's
//! rotation with the streamed one, which is the full local rotation (the rig contract of
//! `signcast-avatar`'s `gltf_export`), and keeps its translation and scale.

use glam::{Mat4, Quat, Vec3, Vec4};
use gltf::Gltf;

use crate::ClientError;

/// One glTF node at rest.
#[derive(Debug, Clone)]
struct Node {
    name: String,
    parent: Option<usize>,
    translation: Vec3,
    rotation: Quat,
    scale: Vec3,
}

/// A morph target kept sparse: only the vertices it moves (most targets touch the face only).
#[derive(Debug, Clone, Default)]
struct Target {
    vertices: Vec<u32>,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
}

#[derive(Debug, Clone)]
struct Primitive {
    /// First vertex of this primitive in the concatenated output.
    offset: usize,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    joints: Vec<[u16; 4]>,
    weights: Vec<[f32; 4]>,
    skin: Option<usize>,
    /// The mesh node (used for unskinned primitives).
    node: usize,
    /// Global morph index (into [`Model::morph_names`]) → this primitive's target.
    targets: Vec<(usize, Target)>,
}

#[derive(Debug, Clone)]
struct Skin {
    joints: Vec<usize>,
    inverse_bind: Vec<Mat4>,
}

/// A skinned avatar read from a `.glb`: node hierarchy, skins, and every mesh primitive with
/// its vertices, joints, weights and morph targets.
#[derive(Debug, Clone)]
pub struct Model {
    nodes: Vec<Node>,
    /// Node indices, parents before children.
    order: Vec<usize>,
    skins: Vec<Skin>,
    primitives: Vec<Primitive>,
    morph_names: Vec<String>,
    vertex_count: usize,
}

/// Vertex positions and normals of every primitive, concatenated in file order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SkinnedMesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
}

/// Which node each streamed bone drives and which morph each streamed weight drives, built
/// once per stream header by [`Model::bind`].
#[derive(Debug, Clone, Default)]
pub struct Binding {
    /// Streamed bone index → node index (None: the avatar has no such node).
    bones: Vec<Option<usize>>,
    /// Streamed morph index → global morph index.
    morphs: Vec<Option<usize>>,
}

impl Binding {
    /// How many streamed bones found a node.
    pub fn bound_bones(&self) -> usize {
        self.bones.iter().flatten().count()
    }

    /// How many streamed morphs found a target.
    pub fn bound_morphs(&self) -> usize {
        self.morphs.iter().flatten().count()
    }
}

fn err(what: impl Into<String>) -> ClientError {
    ClientError::Model(what.into())
}

impl Model {
    /// Read a binary glTF (`.glb`). Only the embedded buffer is read (an avatar glb holds
    /// everything in it); images are not decoded.
    ///
    /// # Errors
    /// [`ClientError::Model`] when the file is not glTF, a buffer is external, or a skinned
    /// primitive lacks joints or weights or has a joint index outside its skin.
    pub fn from_glb(bytes: &[u8]) -> Result<Model, ClientError> {
        let gltf = Gltf::from_slice(bytes).map_err(|e| err(format!("not a glb: {e}")))?;
        let blob = gltf.blob.as_deref();
        let get = |b: gltf::Buffer<'_>| match b.source() {
            gltf::buffer::Source::Bin => blob,
            gltf::buffer::Source::Uri(_) => None,
        };
        let doc = &gltf.document;

        let mut nodes: Vec<Node> = doc
            .nodes()
            .map(|n| {
                let (t, r, s) = n.transform().decomposed();
                Node {
                    name: n.name().unwrap_or_default().to_string(),
                    parent: None,
                    translation: Vec3::from_array(t),
                    rotation: Quat::from_array(r).normalize(),
                    scale: Vec3::from_array(s),
                }
            })
            .collect();
        for n in doc.nodes() {
            for c in n.children() {
                if let Some(child) = nodes.get_mut(c.index()) {
                    child.parent = Some(n.index());
                }
            }
        }
        let order = parent_first(&nodes)?;

        let mut skins = Vec::new();
        for s in doc.skins() {
            let joints: Vec<usize> = s.joints().map(|j| j.index()).collect();
            let inverse_bind: Vec<Mat4> = match s.reader(get).read_inverse_bind_matrices() {
                Some(it) => it.map(|m| Mat4::from_cols_array_2d(&m)).collect(),
                None => vec![Mat4::IDENTITY; joints.len()],
            };
            if inverse_bind.len() != joints.len() {
                return Err(err(format!(
                    "skin {}: {} inverse bind matrices for {} joints",
                    s.index(),
                    inverse_bind.len(),
                    joints.len()
                )));
            }
            skins.push(Skin {
                joints,
                inverse_bind,
            });
        }

        let mut morph_names: Vec<String> = Vec::new();
        let mut primitives = Vec::new();
        let mut vertex_count = 0;
        for node in doc.nodes() {
            let Some(mesh) = node.mesh() else { continue };
            let names = target_names(&mesh);
            for (pi, prim) in mesh.primitives().enumerate() {
                let at = || format!("mesh {} primitive {pi}", mesh.index());
                let reader = prim.reader(get);
                let positions: Vec<Vec3> = reader
                    .read_positions()
                    .ok_or_else(|| err(format!("{}: no POSITION", at())))?
                    .map(Vec3::from_array)
                    .collect();
                let n = positions.len();
                let normals: Vec<Vec3> = match reader.read_normals() {
                    Some(it) => it.map(Vec3::from_array).collect(),
                    None => vec![Vec3::ZERO; n],
                };
                let skin = node.skin().map(|s| s.index());
                let (joints, weights) = if let Some(si) = skin {
                    let joints: Vec<[u16; 4]> = reader
                        .read_joints(0)
                        .ok_or_else(|| err(format!("{}: skinned but no JOINTS_0", at())))?
                        .into_u16()
                        .collect();
                    let weights: Vec<[f32; 4]> = reader
                        .read_weights(0)
                        .ok_or_else(|| err(format!("{}: skinned but no WEIGHTS_0", at())))?
                        .into_f32()
                        .collect();
                    let count = skins.get(si).map_or(0, |s| s.joints.len());
                    if let Some(v) = joints
                        .iter()
                        .position(|j| j.iter().any(|&x| usize::from(x) >= count))
                    {
                        return Err(err(format!(
                            "{}: vertex {v} names a joint outside skin {si}",
                            at()
                        )));
                    }
                    (joints, weights)
                } else {
                    (Vec::new(), Vec::new())
                };
                if normals.len() != n
                    || (skin.is_some() && (joints.len() != n || weights.len() != n))
                {
                    return Err(err(format!("{}: attribute counts differ", at())));
                }
                let mut targets = Vec::new();
                for (ti, (p, nm, _)) in reader.read_morph_targets().enumerate() {
                    let name = names
                        .get(ti)
                        .cloned()
                        .unwrap_or_else(|| format!("target{ti}"));
                    let global = match morph_names.iter().position(|m| *m == name) {
                        Some(g) => g,
                        None => {
                            morph_names.push(name);
                            morph_names.len() - 1
                        }
                    };
                    let dp: Vec<Vec3> = p
                        .map(|it| it.map(Vec3::from_array).collect())
                        .unwrap_or_default();
                    let dn: Vec<Vec3> = nm
                        .map(|it| it.map(Vec3::from_array).collect())
                        .unwrap_or_default();
                    let mut t = Target::default();
                    for v in 0..n {
                        let a = dp.get(v).copied().unwrap_or(Vec3::ZERO);
                        let b = dn.get(v).copied().unwrap_or(Vec3::ZERO);
                        if a != Vec3::ZERO || b != Vec3::ZERO {
                            t.vertices.push(u32::try_from(v).unwrap_or(u32::MAX));
                            t.positions.push(a);
                            t.normals.push(b);
                        }
                    }
                    targets.push((global, t));
                }
                primitives.push(Primitive {
                    offset: vertex_count,
                    positions,
                    normals,
                    joints,
                    weights,
                    skin,
                    node: node.index(),
                    targets,
                });
                vertex_count += n;
            }
        }
        Ok(Model {
            nodes,
            order,
            skins,
            primitives,
            morph_names,
            vertex_count,
        })
    }

    /// Total vertices over all primitives.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// Morph target names (from `extras.targetNames`), each once, in first-seen order.
    pub fn morph_names(&self) -> &[String] {
        &self.morph_names
    }

    /// Names of the nodes that are joints of a skin, in skin order (the first skin first).
    pub fn joint_names(&self) -> Vec<&str> {
        let mut out = Vec::new();
        for s in &self.skins {
            for &j in &s.joints {
                if let Some(n) = self.nodes.get(j)
                    && !out.contains(&n.name.as_str())
                {
                    out.push(n.name.as_str());
                }
            }
        }
        out
    }

    /// Match streamed bone and morph names (a stream header's order) to nodes and targets by
    /// name.
    pub fn bind(&self, bones: &[String], morphs: &[String]) -> Binding {
        Binding {
            bones: bones
                .iter()
                .map(|b| self.nodes.iter().position(|n| n.name == *b))
                .collect(),
            morphs: morphs
                .iter()
                .map(|m| self.morph_names.iter().position(|n| n == m))
                .collect(),
        }
    }

    /// A reusable skinning state for this model.
    pub fn skinner(&self) -> Skinner<'_> {
        Skinner {
            model: self,
            world: vec![Mat4::IDENTITY; self.nodes.len()],
            rotations: self.nodes.iter().map(|n| n.rotation).collect(),
            morph_weights: vec![0.0; self.morph_names.len()],
            joint_mats: Vec::new(),
            scratch_p: Vec::new(),
            scratch_n: Vec::new(),
            out: SkinnedMesh {
                positions: vec![Vec3::ZERO; self.vertex_count],
                normals: vec![Vec3::ZERO; self.vertex_count],
            },
        }
    }
}

/// Morph names of a mesh: `extras.targetNames`, the convention three.js and our exporter use.
fn target_names(mesh: &gltf::Mesh<'_>) -> Vec<String> {
    let Some(raw) = mesh.extras() else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(raw.get()) else {
        return Vec::new();
    };
    v.get("targetNames")
        .and_then(|t| t.as_array())
        .map(|a| {
            a.iter()
                .map(|s| s.as_str().unwrap_or_default().to_string())
                .collect()
        })
        .unwrap_or_default()
}

/// Nodes ordered parents first (by depth); a cycle (invalid glTF) is an error, not a hang.
fn parent_first(nodes: &[Node]) -> Result<Vec<usize>, ClientError> {
    let mut depth = Vec::with_capacity(nodes.len());
    for start in 0..nodes.len() {
        let mut d = 0usize;
        let mut cur = nodes.get(start).and_then(|n| n.parent);
        while let Some(p) = cur {
            d += 1;
            if d > nodes.len() {
                return Err(err(format!("node {start} is its own ancestor")));
            }
            cur = nodes.get(p).and_then(|n| n.parent);
        }
        depth.push(d);
    }
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&i| depth.get(i).copied().unwrap_or(0));
    Ok(order)
}

/// Skinning state for one model: current rotations and weights and the output buffers, reused
/// from frame to frame so a frame allocates nothing.
#[derive(Debug)]
pub struct Skinner<'m> {
    model: &'m Model,
    world: Vec<Mat4>,
    rotations: Vec<Quat>,
    morph_weights: Vec<f32>,
    joint_mats: Vec<Mat4>,
    scratch_p: Vec<Vec3>,
    scratch_n: Vec<Vec3>,
    out: SkinnedMesh,
}

impl Skinner<'_> {
    /// Set the pose from streamed rotations (x y z w) and morph weights, in the order
    /// `binding` was built for. Missing values keep their previous value.
    pub fn set_pose(&mut self, binding: &Binding, rotations: &[Quat], weights: &[f32]) {
        for (node, q) in binding.bones.iter().zip(rotations) {
            if let Some(slot) = node.and_then(|n| self.rotations.get_mut(n)) {
                *slot = *q;
            }
        }
        for (morph, w) in binding.morphs.iter().zip(weights) {
            if let Some(slot) = morph.and_then(|m| self.morph_weights.get_mut(m)) {
                *slot = *w;
            }
        }
    }

    /// Set one node's local rotation by node name; false when there is no such node.
    pub fn set_rotation(&mut self, node: &str, rotation: Quat) -> bool {
        match self.model.nodes.iter().position(|n| n.name == node) {
            Some(i) => {
                if let Some(slot) = self.rotations.get_mut(i) {
                    *slot = rotation;
                }
                true
            }
            None => false,
        }
    }

    /// Set one morph weight by name; false when there is no such morph.
    pub fn set_morph(&mut self, morph: &str, weight: f32) -> bool {
        match self.model.morph_names.iter().position(|n| n == morph) {
            Some(i) => {
                if let Some(slot) = self.morph_weights.get_mut(i) {
                    *slot = weight;
                }
                true
            }
            None => false,
        }
    }

    /// World matrix of a node in the current pose (after [`Skinner::skin`]).
    pub fn world(&self, node: &str) -> Option<Mat4> {
        let i = self.model.nodes.iter().position(|n| n.name == node)?;
        self.world.get(i).copied()
    }

    /// Skin every primitive in the current pose.
    pub fn skin(&mut self) -> &SkinnedMesh {
        let model = self.model;
        for &i in &model.order {
            let Some(n) = model.nodes.get(i) else {
                continue;
            };
            let r = self.rotations.get(i).copied().unwrap_or(n.rotation);
            let local = Mat4::from_scale_rotation_translation(n.scale, r, n.translation);
            let parent = n.parent.and_then(|p| self.world.get(p)).copied();
            if let Some(slot) = self.world.get_mut(i) {
                *slot = match parent {
                    Some(pw) => pw * local,
                    None => local,
                };
            }
        }
        for prim in &model.primitives {
            let count = prim.positions.len();
            // Morphs first (bind space), only for the targets that are switched on.
            self.scratch_p.clear();
            self.scratch_p.extend_from_slice(&prim.positions);
            self.scratch_n.clear();
            self.scratch_n.extend_from_slice(&prim.normals);
            for (global, t) in &prim.targets {
                let w = self.morph_weights.get(*global).copied().unwrap_or(0.0);
                if w == 0.0 {
                    continue;
                }
                for ((&v, dp), dn) in t.vertices.iter().zip(&t.positions).zip(&t.normals) {
                    if let Some(p) = self.scratch_p.get_mut(v as usize) {
                        *p += *dp * w;
                    }
                    if let Some(n) = self.scratch_n.get_mut(v as usize) {
                        *n += *dn * w;
                    }
                }
            }
            let Some(out_p) = self.out.positions.get_mut(prim.offset..prim.offset + count) else {
                continue;
            };
            let Some(out_n) = self.out.normals.get_mut(prim.offset..prim.offset + count) else {
                continue;
            };
            match prim.skin.and_then(|s| model.skins.get(s)) {
                Some(skin) => {
                    self.joint_mats.clear();
                    self.joint_mats
                        .extend(skin.joints.iter().zip(&skin.inverse_bind).map(|(&j, ibm)| {
                            self.world.get(j).copied().unwrap_or(Mat4::IDENTITY) * *ibm
                        }));
                    let mats = &self.joint_mats;
                    let inputs = self
                        .scratch_p
                        .iter()
                        .zip(&self.scratch_n)
                        .zip(prim.joints.iter().zip(&prim.weights));
                    for (((p, n), (j, w)), (op, on)) in
                        inputs.zip(out_p.iter_mut().zip(out_n.iter_mut()))
                    {
                        let m = blend(mats, j, w);
                        *op = m.transform_point3(*p);
                        *on = m.transform_vector3(*n).normalize_or_zero();
                    }
                }
                None => {
                    let m = self.world.get(prim.node).copied().unwrap_or(Mat4::IDENTITY);
                    for (((p, n), op), on) in self
                        .scratch_p
                        .iter()
                        .zip(&self.scratch_n)
                        .zip(out_p)
                        .zip(out_n)
                    {
                        *op = m.transform_point3(*p);
                        *on = m.transform_vector3(*n).normalize_or_zero();
                    }
                }
            }
        }
        &self.out
    }

    /// The last skinned result.
    pub fn mesh(&self) -> &SkinnedMesh {
        &self.out
    }
}

/// `Σ wᵢ·Mᵢ` over the (at most 4) influences; zero weights are skipped.
#[inline]
fn blend(mats: &[Mat4], j: &[u16; 4], w: &[f32; 4]) -> Mat4 {
    let mut cols = [Vec4::ZERO; 4];
    for k in 0..4 {
        let wk = w[k];
        if wk == 0.0 {
            continue;
        }
        if let Some(m) = mats.get(usize::from(j[k])) {
            cols[0] += m.x_axis * wk;
            cols[1] += m.y_axis * wk;
            cols[2] += m.z_axis * wk;
            cols[3] += m.w_axis * wk;
        }
    }
    Mat4::from_cols(cols[0], cols[1], cols[2], cols[3])
}
