//! The avatar as the renderer sees it: a skinned, morphable, textured mesh and its skeleton,
//! read from a glTF 2.0 binary (.glb).
//!
//! Every mesh primitive of the default scene is merged into one vertex and index buffer, with
//! joint indices into one shared joint palette (skins concatenated; an unskinned mesh becomes
//! one rigid pseudo-joint on its node), so that a frame is one bone upload and a few draws.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Mat4, Quat, Vec3};
use signcast_clip::{Clip, Pose};

use crate::RenderError;

/// Vertices of one primitive beyond this are refused: a sparse accessor can claim any count
/// without carrying data, and allocations follow the count.
const MAX_VERTICES: usize = 4_000_000;
/// Dense morph deltas beyond this many floats (256 MB) are refused for the same reason.
const MAX_MORPH_FLOATS: usize = 64 * 1024 * 1024;

static NEXT_MODEL_ID: AtomicU64 = AtomicU64::new(1);

/// One vertex as the GPU reads it (64 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct GpuVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    pub joints: [u32; 4],
    pub weights: [f32; 4],
}

/// A node of the scene with its rest transform.
#[derive(Debug, Clone)]
pub struct SkeletonNode {
    /// The node's glTF name (for avatar glbs: the bone name).
    pub name: String,
    /// Another name the node answers to (`extras.arp` of the default avatar: the 4-character
    /// JASigning bone name).
    pub alias: Option<String>,
    /// Index of the parent in [`RenderModel::nodes`]; parents come before their children.
    pub parent: Option<usize>,
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

impl SkeletonNode {
    fn local_matrix(&self, rotation: Quat) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, rotation, self.translation)
    }

    fn answers_to(&self, name: &str) -> bool {
        self.name == name || self.alias.as_deref() == Some(name)
    }
}

/// An RGBA8 (sRGB) image.
#[derive(Debug, Clone)]
pub(crate) struct Rgba8Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

#[derive(Debug, Clone)]
pub(crate) struct Material {
    pub base_colour: [f32; 4],
    /// Index into [`RenderModel::textures`].
    pub texture: Option<usize>,
    pub double_sided: bool,
    pub repeat: bool,
}

/// A run of indices drawn with one material.
#[derive(Debug, Clone)]
pub(crate) struct Draw {
    pub first_index: u32,
    pub index_count: u32,
    pub material: usize,
}

#[derive(Debug, Clone)]
pub(crate) struct Joint {
    pub node: usize,
    pub inverse_bind: Mat4,
}

/// A loaded avatar: merged mesh, morph deltas, materials and skeleton. Cheap to share between
/// renders; the renderer keeps its GPU copy of the last model it drew.
#[derive(Debug, Clone)]
pub struct RenderModel {
    pub(crate) id: u64,
    nodes: Vec<SkeletonNode>,
    pub(crate) vertices: Vec<GpuVertex>,
    pub(crate) indices: Vec<u32>,
    pub(crate) draws: Vec<Draw>,
    pub(crate) materials: Vec<Material>,
    pub(crate) textures: Vec<Rgba8Image>,
    morph_names: Vec<String>,
    /// `[morph][vertex][xyz]`, dense.
    pub(crate) morph_deltas: Vec<f32>,
    morph_defaults: Vec<f32>,
    pub(crate) joints: Vec<Joint>,
    bind_min: Vec3,
    bind_max: Vec3,
}

/// How a clip's tracks map onto a model: the node each bone track drives and the morph each
/// morph track drives. Made once per clip by [`RenderModel::bind`].
#[derive(Debug, Clone, Default)]
pub struct ClipBinding {
    bone_nodes: Vec<Option<usize>>,
    morph_slots: Vec<Option<usize>>,
    /// Clip bones the model has no node for (they are ignored).
    pub unmatched_bones: Vec<String>,
    /// Clip morphs the model has no target for (they are ignored).
    pub unmatched_morphs: Vec<String>,
}

impl RenderModel {
    /// Read a glTF 2.0 binary. Everything is checked; a broken file gives an error naming the
    /// mesh, primitive or accessor, never a panic.
    pub fn from_glb(bytes: &[u8]) -> Result<RenderModel, RenderError> {
        let (document, buffers, images) = gltf::import_slice(bytes)
            .map_err(|e| RenderError::Model(format!("not a readable glTF binary: {e}")))?;
        let mut builder = Builder::default();
        builder.nodes(&document)?;
        builder.meshes(&document, &buffers)?;
        builder.textures(&document, &images)?;
        builder.finish()
    }

    /// The scene's nodes, parents before children.
    pub fn nodes(&self) -> &[SkeletonNode] {
        &self.nodes
    }

    /// The index of the node called `name` (its glTF name or its alias).
    pub fn node_index(&self, name: &str) -> Option<usize> {
        self.nodes
            .iter()
            .position(|n| n.name == name)
            .or_else(|| self.nodes.iter().position(|n| n.answers_to(name)))
    }

    /// The morph target names, in the order of the model's weight slots.
    pub fn morph_names(&self) -> &[String] {
        &self.morph_names
    }

    /// Number of vertices and triangles drawn per frame.
    pub fn counts(&self) -> (usize, usize) {
        (self.vertices.len(), self.indices.len() / 3)
    }

    /// The axis-aligned bounds of the mesh in its bind pose (world space, metres).
    pub fn bind_bounds(&self) -> (Vec3, Vec3) {
        (self.bind_min, self.bind_max)
    }

    /// Map a clip's bone tracks to nodes (by name or alias) and its morph tracks to targets.
    pub fn bind(&self, clip: &Clip) -> ClipBinding {
        let mut binding = ClipBinding::default();
        for track in &clip.bones {
            let node = self.node_index(&track.bone);
            if node.is_none() {
                binding.unmatched_bones.push(track.bone.to_string());
            }
            binding.bone_nodes.push(node);
        }
        for track in &clip.morphs {
            let slot = self.morph_names.iter().position(|m| **m == *track.morph);
            if slot.is_none() {
                binding.unmatched_morphs.push(track.morph.to_string());
            }
            binding.morph_slots.push(slot);
        }
        binding
    }

    /// World matrices of every node (in [`Self::nodes`] order) for a pose: a clip rotation for
    /// a bone replaces its node's local rotation; translations and scales stay at rest.
    pub fn world_matrices(&self, binding: &ClipBinding, pose: &Pose, out: &mut Vec<Mat4>) {
        let mut rotations: Vec<Quat> = self.nodes.iter().map(|n| n.rotation).collect();
        for (node, q) in binding.bone_nodes.iter().zip(&pose.rotations) {
            if let (Some(node), true) = (node, q.is_finite() && q.length_squared() > 1e-12)
                && let Some(r) = rotations.get_mut(*node)
            {
                *r = q.normalize();
            }
        }
        out.clear();
        for (i, node) in self.nodes.iter().enumerate() {
            let local = node.local_matrix(rotations[i]);
            let world = match node.parent.and_then(|p| out.get(p)) {
                Some(parent) => *parent * local,
                None => local,
            };
            out.push(world);
        }
    }

    /// World matrices of the rest pose.
    pub fn rest_world_matrices(&self) -> Vec<Mat4> {
        let mut out = Vec::with_capacity(self.nodes.len());
        self.world_matrices(&ClipBinding::default(), &Pose::default(), &mut out);
        out
    }

    /// The local rotation that turns node `name` from its rest pose by `world_delta`, a
    /// rotation in world axes about the joint (with its parents at rest): a way to write
    /// motions for any rig without knowing its joint frames (tests, demos).
    pub fn local_rotation_turned(&self, name: &str, world_delta: Quat) -> Option<Quat> {
        let index = self.node_index(name)?;
        let node = self.nodes.get(index)?;
        let world = self.rest_world_matrices();
        let parent = node
            .parent
            .and_then(|p| world.get(p))
            .map_or(Quat::IDENTITY, |m| Quat::from_mat4(m).normalize());
        Some((parent.inverse() * world_delta * parent * node.rotation).normalize())
    }

    /// Skin matrices (one per palette joint) from world matrices.
    pub(crate) fn skin_matrices(&self, world: &[Mat4], out: &mut Vec<[f32; 16]>) {
        out.clear();
        out.extend(self.joints.iter().map(|j| {
            let w = world.get(j.node).copied().unwrap_or(Mat4::IDENTITY);
            (w * j.inverse_bind).to_cols_array()
        }));
    }

    /// Morph weights (one per model slot) for a pose: the mesh defaults, overridden by the
    /// clip's tracks.
    pub fn morph_weights(&self, binding: &ClipBinding, pose: &Pose, out: &mut Vec<f32>) {
        out.clear();
        out.extend_from_slice(&self.morph_defaults);
        for (slot, w) in binding.morph_slots.iter().zip(&pose.morph_weights) {
            if let (Some(slot), true) = (slot, w.is_finite())
                && let Some(v) = out.get_mut(*slot)
            {
                *v = *w;
            }
        }
    }
}

#[derive(Default)]
struct Builder {
    nodes: Vec<SkeletonNode>,
    /// glTF node index → our node index (nodes of the default scene only).
    node_map: Vec<Option<usize>>,
    vertices: Vec<GpuVertex>,
    indices: Vec<u32>,
    draws: Vec<Draw>,
    materials: Vec<Material>,
    textures: Vec<Rgba8Image>,
    /// glTF image index → texture slot.
    material_images: Vec<Option<usize>>,
    morph_names: Vec<String>,
    morph_defaults: Vec<f32>,
    /// (morph slot, first vertex, deltas) gathered before the dense array is laid out.
    morph_runs: Vec<(usize, usize, Vec<[f32; 3]>)>,
    joints: Vec<Joint>,
    /// glTF skin index → first palette joint.
    skin_base: HashMap<usize, usize>,
    /// glTF material index → our material (the default material is appended on demand).
    material_map: HashMap<Option<usize>, usize>,
}

fn alias_of(extras: &gltf::json::Extras) -> Option<String> {
    let raw = extras.as_ref()?;
    let value: serde_json::Value = serde_json::from_str(raw.get()).ok()?;
    value.get("arp")?.as_str().map(str::to_owned)
}

fn target_names(extras: &gltf::json::Extras) -> Vec<String> {
    let Some(raw) = extras.as_ref() else {
        return Vec::new();
    };
    let Ok(value) = serde_json::from_str::<serde_json::Value>(raw.get()) else {
        return Vec::new();
    };
    value
        .get("targetNames")
        .and_then(|v| v.as_array())
        .map(|a| {
            a.iter()
                .map(|n| n.as_str().unwrap_or_default().to_owned())
                .collect()
        })
        .unwrap_or_default()
}

impl Builder {
    fn nodes(&mut self, document: &gltf::Document) -> Result<(), RenderError> {
        let scene = document
            .default_scene()
            .or_else(|| document.scenes().next())
            .ok_or_else(|| RenderError::Model("the glb has no scene".into()))?;
        self.node_map = vec![None; document.nodes().len()];
        // Depth-first from the roots, so that parents precede children; the visited map also
        // stops a (malformed) cycle.
        let mut stack: Vec<(gltf::Node<'_>, Option<usize>)> =
            scene.nodes().map(|n| (n, None)).collect();
        stack.reverse();
        while let Some((node, parent)) = stack.pop() {
            let slot = self
                .node_map
                .get_mut(node.index())
                .ok_or_else(|| RenderError::Model(format!("node {} out of range", node.index())))?;
            if slot.is_some() {
                return Err(RenderError::Model(format!(
                    "node {} ({}) appears twice in the scene graph",
                    node.index(),
                    node.name().unwrap_or("unnamed")
                )));
            }
            let index = self.nodes.len();
            *slot = Some(index);
            let (t, r, s) = node.transform().decomposed();
            let rotation = Quat::from_array(r);
            self.nodes.push(SkeletonNode {
                name: node.name().unwrap_or_default().to_owned(),
                alias: alias_of(node.extras()),
                parent,
                translation: Vec3::from_array(t),
                rotation: if rotation.is_finite() && rotation.length_squared() > 1e-12 {
                    rotation.normalize()
                } else {
                    Quat::IDENTITY
                },
                scale: Vec3::from_array(s),
            });
            let mut children: Vec<_> = node.children().map(|c| (c, Some(index))).collect();
            children.reverse();
            stack.extend(children);
        }
        Ok(())
    }

    fn our_node(&self, gltf_index: usize) -> Result<usize, RenderError> {
        self.node_map
            .get(gltf_index)
            .copied()
            .flatten()
            .ok_or_else(|| {
                RenderError::Model(format!("node {gltf_index} is not in the rendered scene"))
            })
    }

    fn skin_palette(
        &mut self,
        skin: &gltf::Skin<'_>,
        buffers: &[gltf::buffer::Data],
    ) -> Result<(usize, usize), RenderError> {
        let count = skin.joints().len();
        if let Some(base) = self.skin_base.get(&skin.index()) {
            return Ok((*base, count));
        }
        let base = self.joints.len();
        let reader = skin.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let ibms: Vec<Mat4> = match reader.read_inverse_bind_matrices() {
            Some(iter) => iter.map(|m| Mat4::from_cols_array_2d(&m)).collect(),
            None => vec![Mat4::IDENTITY; count],
        };
        if ibms.len() < count {
            return Err(RenderError::Model(format!(
                "skin {}: {} inverse bind matrices for {count} joints",
                skin.index(),
                ibms.len()
            )));
        }
        for (joint, ibm) in skin.joints().zip(ibms) {
            let node = self.our_node(joint.index())?;
            self.joints.push(Joint {
                node,
                inverse_bind: ibm,
            });
        }
        self.skin_base.insert(skin.index(), base);
        Ok((base, count))
    }

    fn material(&mut self, material: gltf::Material<'_>) -> usize {
        if let Some(m) = self.material_map.get(&material.index()) {
            return *m;
        }
        let pbr = material.pbr_metallic_roughness();
        let texture = pbr.base_color_texture().map(|info| info.texture());
        let repeat = texture
            .as_ref()
            .is_none_or(|t| t.sampler().wrap_s() != gltf::texture::WrappingMode::ClampToEdge);
        let slot = self.materials.len();
        self.materials.push(Material {
            base_colour: pbr.base_color_factor(),
            // Resolved to a texture slot once the images are converted.
            texture: texture.map(|t| t.source().index()),
            double_sided: material.double_sided(),
            repeat,
        });
        self.material_map.insert(material.index(), slot);
        slot
    }

    fn meshes(
        &mut self,
        document: &gltf::Document,
        buffers: &[gltf::buffer::Data],
    ) -> Result<(), RenderError> {
        for gnode in document.nodes() {
            let Some(mesh) = gnode.mesh() else { continue };
            let Some(Some(node)) = self.node_map.get(gnode.index()).copied() else {
                continue;
            };
            let mesh_name = mesh.name().unwrap_or("unnamed").to_owned();
            let (joint_base, joint_count, rigid) = match gnode.skin() {
                Some(skin) => {
                    let (b, c) = self.skin_palette(&skin, buffers)?;
                    (b, c, false)
                }
                None => {
                    // A rigid mesh follows its node: one pseudo-joint whose bind is identity.
                    let base = self.joints.len();
                    self.joints.push(Joint {
                        node,
                        inverse_bind: Mat4::IDENTITY,
                    });
                    (base, 1, true)
                }
            };
            let names = target_names(mesh.extras());
            let defaults: Vec<f32> = mesh.weights().map(<[f32]>::to_vec).unwrap_or_default();
            for prim in mesh.primitives() {
                let what = format!(
                    "mesh {} ({mesh_name}) primitive {}",
                    mesh.index(),
                    prim.index()
                );
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    tracing::warn!("{what}: mode {:?} is not drawn", prim.mode());
                    continue;
                }
                self.primitive(
                    &prim,
                    buffers,
                    &what,
                    joint_base,
                    joint_count,
                    rigid,
                    &names,
                    &defaults,
                    &mesh_name,
                )?;
            }
        }
        if self.vertices.is_empty() || self.indices.is_empty() {
            return Err(RenderError::Model(
                "the scene has no triangle mesh to draw".into(),
            ));
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn primitive(
        &mut self,
        prim: &gltf::Primitive<'_>,
        buffers: &[gltf::buffer::Data],
        what: &str,
        joint_base: usize,
        joint_count: usize,
        rigid: bool,
        names: &[String],
        defaults: &[f32],
        mesh_name: &str,
    ) -> Result<(), RenderError> {
        let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let Some(pos_acc) = prim.get(&gltf::Semantic::Positions) else {
            return Err(RenderError::Model(format!("{what}: no POSITION")));
        };
        if pos_acc.count() > MAX_VERTICES {
            return Err(RenderError::Model(format!(
                "{what}: {} vertices (more than {MAX_VERTICES})",
                pos_acc.count()
            )));
        }
        let positions: Vec<[f32; 3]> = reader
            .read_positions()
            .ok_or_else(|| RenderError::Model(format!("{what}: POSITION unreadable")))?
            .collect();
        let n = positions.len();
        let first_vertex = self.vertices.len();
        if first_vertex + n > MAX_VERTICES {
            return Err(RenderError::Model(format!(
                "{what}: more than {MAX_VERTICES} vertices in all"
            )));
        }
        let indices: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..n as u32).collect(),
        };
        if let Some((at, bad)) = indices.iter().enumerate().find(|(_, i)| **i as usize >= n) {
            return Err(RenderError::Model(format!(
                "{what}: index {at} is {bad}, past the {n} vertices"
            )));
        }
        let indices: Vec<u32> = indices
            .chunks_exact(3)
            .flatten()
            .map(|i| i + first_vertex as u32)
            .collect();
        let normals: Vec<[f32; 3]> = match reader.read_normals() {
            Some(it) => it.collect(),
            None => face_normals(&positions, &indices, first_vertex),
        };
        let uvs: Vec<[f32; 2]> = match reader.read_tex_coords(0) {
            Some(it) => it.into_f32().collect(),
            None => vec![[0.0; 2]; n],
        };
        let joints: Vec<[u16; 4]> = match (rigid, reader.read_joints(0)) {
            (false, Some(it)) => it.into_u16().collect(),
            _ => vec![[0; 4]; n],
        };
        let weights: Vec<[f32; 4]> = match (rigid, reader.read_weights(0)) {
            (false, Some(it)) => it.into_f32().collect(),
            _ => vec![[1.0, 0.0, 0.0, 0.0]; n],
        };
        for (name, len) in [
            ("NORMAL", normals.len()),
            ("TEXCOORD_0", uvs.len()),
            ("JOINTS_0", joints.len()),
            ("WEIGHTS_0", weights.len()),
        ] {
            if len != n {
                return Err(RenderError::Model(format!(
                    "{what}: {name} has {len} entries for {n} vertices"
                )));
            }
        }
        for i in 0..n {
            let j = joints[i];
            if let Some(bad) = j.iter().find(|j| **j as usize >= joint_count) {
                return Err(RenderError::Model(format!(
                    "{what}: vertex {i} uses joint {bad}, the skin has {joint_count}"
                )));
            }
            let mut w = weights[i];
            let sum: f32 = w.iter().sum();
            if sum.is_finite() && sum > 1e-6 {
                w.iter_mut().for_each(|x| *x /= sum);
            } else {
                w = [1.0, 0.0, 0.0, 0.0];
            }
            self.vertices.push(GpuVertex {
                position: positions[i],
                normal: normals[i],
                uv: uvs[i],
                joints: j.map(|j| joint_base as u32 + u32::from(j)),
                weights: w,
            });
        }
        for (t, target) in reader.read_morph_targets().enumerate() {
            let name = names
                .get(t)
                .filter(|s| !s.is_empty())
                .cloned()
                .unwrap_or_else(|| format!("{mesh_name}#{t}"));
            let slot = match self.morph_names.iter().position(|m| *m == name) {
                Some(s) => s,
                None => {
                    self.morph_names.push(name);
                    self.morph_defaults
                        .push(defaults.get(t).copied().unwrap_or(0.0));
                    self.morph_names.len() - 1
                }
            };
            let Some(deltas) = target.0 else { continue };
            let deltas: Vec<[f32; 3]> = deltas.collect();
            if deltas.len() != n {
                return Err(RenderError::Model(format!(
                    "{what}: morph target {t} has {} positions for {n} vertices",
                    deltas.len()
                )));
            }
            if deltas.iter().any(|d| d.iter().any(|x| *x != 0.0)) {
                self.morph_runs.push((slot, first_vertex, deltas));
            }
        }
        let material = self.material(prim.material());
        self.draws.push(Draw {
            first_index: self.indices.len() as u32,
            index_count: indices.len() as u32,
            material,
        });
        self.indices.extend(indices);
        Ok(())
    }

    fn textures(
        &mut self,
        document: &gltf::Document,
        images: &[gltf::image::Data],
    ) -> Result<(), RenderError> {
        self.material_images = vec![None; document.images().len()];
        for material in &mut self.materials {
            let Some(image) = material.texture else {
                continue;
            };
            if let Some(Some(slot)) = self.material_images.get(image) {
                material.texture = Some(*slot);
                continue;
            }
            let data = images
                .get(image)
                .ok_or_else(|| RenderError::Model(format!("image {image} missing")))?;
            let rgba = to_rgba8(data).ok_or_else(|| {
                RenderError::Model(format!(
                    "image {image}: unsupported pixel format {:?}",
                    data.format
                ))
            })?;
            let slot = self.textures.len();
            self.textures.push(rgba);
            if let Some(s) = self.material_images.get_mut(image) {
                *s = Some(slot);
            }
            material.texture = Some(slot);
        }
        Ok(())
    }

    fn finish(self) -> Result<RenderModel, RenderError> {
        let vertex_count = self.vertices.len();
        let morph_count = self.morph_names.len();
        let floats = morph_count
            .checked_mul(vertex_count)
            .and_then(|x| x.checked_mul(3))
            .filter(|x| *x <= MAX_MORPH_FLOATS)
            .ok_or_else(|| {
                RenderError::Model(format!(
                    "{morph_count} morph targets × {vertex_count} vertices is too large to render"
                ))
            })?;
        let mut morph_deltas = vec![0.0f32; floats];
        for (slot, first, deltas) in self.morph_runs {
            let start = (slot * vertex_count + first) * 3;
            for (k, d) in deltas.iter().enumerate() {
                if let Some(dst) = morph_deltas.get_mut(start + k * 3..start + k * 3 + 3) {
                    dst.copy_from_slice(d);
                }
            }
        }
        let mut model = RenderModel {
            id: NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed),
            nodes: self.nodes,
            vertices: self.vertices,
            indices: self.indices,
            draws: self.draws,
            materials: self.materials,
            textures: self.textures,
            morph_names: self.morph_names,
            morph_deltas,
            morph_defaults: self.morph_defaults,
            joints: self.joints,
            bind_min: Vec3::ZERO,
            bind_max: Vec3::ZERO,
        };
        // Bounds of the mesh as the rest pose draws it (CPU skinning, once).
        let world = model.rest_world_matrices();
        let mut skin = Vec::new();
        model.skin_matrices(&world, &mut skin);
        let skin: Vec<Mat4> = skin.iter().map(Mat4::from_cols_array).collect();
        let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for v in &model.vertices {
            let mut m = Mat4::ZERO;
            for (j, w) in v.joints.iter().zip(v.weights) {
                if let Some(s) = skin.get(*j as usize) {
                    m += *s * w;
                }
            }
            let p = m.transform_point3(Vec3::from_array(v.position));
            if p.is_finite() {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        if lo.x > hi.x {
            return Err(RenderError::Model(
                "no finite vertex position in the mesh".into(),
            ));
        }
        model.bind_min = lo;
        model.bind_max = hi;
        Ok(model)
    }
}

/// Vertex normals from area-weighted face normals, for meshes that carry none.
fn face_normals(positions: &[[f32; 3]], indices: &[u32], first_vertex: usize) -> Vec<[f32; 3]> {
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let idx = [0, 1, 2].map(|k| tri[k] as usize - first_vertex);
        let p = idx.map(|i| Vec3::from_array(positions[i]));
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        for i in idx {
            acc[i] += n;
        }
    }
    acc.iter()
        .map(|n| n.normalize_or(Vec3::Y).to_array())
        .collect()
}

fn to_rgba8(data: &gltf::image::Data) -> Option<Rgba8Image> {
    use gltf::image::Format;
    let px = data.width as usize * data.height as usize;
    let (channels, bytes_per) = match data.format {
        Format::R8 => (1, 1),
        Format::R8G8 => (2, 1),
        Format::R8G8B8 => (3, 1),
        Format::R8G8B8A8 => (4, 1),
        Format::R16 => (1, 2),
        Format::R16G16 => (2, 2),
        Format::R16G16B16 => (3, 2),
        Format::R16G16B16A16 => (4, 2),
        _ => return None,
    };
    let stride = channels * bytes_per;
    if data.pixels.len() < px * stride || px == 0 {
        return None;
    }
    let mut pixels = Vec::with_capacity(px * 4);
    for p in data.pixels.chunks_exact(stride).take(px) {
        // 16-bit channels are little-endian after the importer; keep the high byte.
        let c = |k: usize| p[k * bytes_per + bytes_per - 1];
        let rgba = match channels {
            1 => [c(0), c(0), c(0), 255],
            2 => [c(0), c(0), c(0), c(1)],
            3 => [c(0), c(1), c(2), 255],
            _ => [c(0), c(1), c(2), c(3)],
        };
        pixels.extend_from_slice(&rgba);
    }
    Some(Rgba8Image {
        width: data.width,
        height: data.height,
        pixels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        for bytes in [
            &b""[..],
            b"glTF",
            b"glTF\x02\0\0\0\xff\xff\xff\xff",
            &[0u8; 100],
        ] {
            assert!(matches!(
                RenderModel::from_glb(bytes),
                Err(RenderError::Model(_))
            ));
        }
    }
}
