//! Reading a glTF 2.0 binary into what the importer needs: the node tree with rest world
//! transforms, the skinned primitives posed at rest (positions, normals, morph deltas in
//! world space), the texture, and any VRM humanoid bone table.

use std::collections::HashMap;

use glam::{Mat3, Mat4, Vec2, Vec3};

use super::ImportError;

/// A node of the source scene.
#[derive(Debug, Clone)]
pub struct SourceNode {
    /// Node name (`node{i}` when it has none).
    pub name: String,
    /// Parent node index.
    pub parent: Option<usize>,
    /// Rest world transform.
    pub world: Mat4,
    /// Bone tail in world space, when the exporter recorded it in `extras.tail` (MPFB does).
    pub tail: Option<Vec3>,
}

/// One skinned triangle primitive, at rest, in world space.
#[derive(Debug, Clone, Default)]
pub struct Primitive {
    /// Name of the mesh it belongs to.
    pub mesh: String,
    /// Rest positions (skinned with the bind matrices).
    pub positions: Vec<Vec3>,
    /// Rest normals (unit).
    pub normals: Vec<Vec3>,
    /// UVs, glTF convention (v down).
    pub uvs: Vec<Vec2>,
    /// Per vertex: (node index, weight) influences.
    pub links: Vec<Vec<(usize, f32)>>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
    /// Morph targets: name and world-space position delta per vertex.
    pub morphs: Vec<(String, Vec<Vec3>)>,
}

/// The parts of a glb the importer uses.
#[derive(Debug, Clone, Default)]
pub struct Source {
    /// All nodes.
    pub nodes: Vec<SourceNode>,
    /// Skinned primitives.
    pub primitives: Vec<Primitive>,
    /// The base-colour texture as PNG bytes, if embedded and PNG.
    pub texture_png: Option<Vec<u8>>,
    /// VRM humanoid table (bone name → node index) from the `VRM` / `VRMC_vrm` extension.
    pub vrm_bones: HashMap<String, usize>,
    /// Things skipped (unskinned meshes, non-triangle primitives, …).
    pub warnings: Vec<String>,
}

fn mat(m: [[f32; 4]; 4]) -> Mat4 {
    Mat4::from_cols_array_2d(&m)
}

/// Parses a glb (or a glTF JSON with embedded buffers: only the GLB binary chunk is read).
pub fn read(bytes: &[u8]) -> Result<Source, ImportError> {
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| ImportError::Gltf(e.to_string()))?;
    let blob = gltf.blob.as_deref();
    let buffer = |b: gltf::Buffer<'_>| -> Option<&[u8]> {
        match b.source() {
            gltf::buffer::Source::Bin => blob,
            gltf::buffer::Source::Uri(_) => None,
        }
    };
    let doc = &gltf.document;
    let mut out = Source::default();

    // Nodes, parents, world transforms.
    let count = doc.nodes().len();
    let mut parent = vec![None; count];
    for n in doc.nodes() {
        for c in n.children() {
            if let Some(slot) = parent.get_mut(c.index()) {
                *slot = Some(n.index());
            }
        }
    }
    let locals: Vec<Mat4> = doc.nodes().map(|n| mat(n.transform().matrix())).collect();
    let mut world: Vec<Option<Mat4>> = vec![None; count];
    // Parents can come after children in glTF; resolve by walking up (depth ≤ count).
    for i in 0..count {
        let mut chain = vec![i];
        let mut cur = i;
        while let Some(p) = parent.get(cur).copied().flatten() {
            if chain.len() > count || world.get(p).is_some_and(Option::is_some) {
                chain.push(p);
                break;
            }
            chain.push(p);
            cur = p;
        }
        let mut acc = Mat4::IDENTITY;
        for &n in chain.iter().rev() {
            if let Some(Some(w)) = world.get(n) {
                acc = *w;
                continue;
            }
            acc *= locals.get(n).copied().unwrap_or(Mat4::IDENTITY);
            if let Some(slot) = world.get_mut(n) {
                *slot = Some(acc);
            }
        }
    }
    for n in doc.nodes() {
        let tail = n
            .extras()
            .as_ref()
            .and_then(|raw| serde_json::from_str::<serde_json::Value>(raw.get()).ok())
            .and_then(|v| {
                let t = v.get("tail")?.as_array()?;
                let c: Vec<f32> = t
                    .iter()
                    .filter_map(|x| x.as_f64())
                    .map(|x| x as f32)
                    .collect();
                (c.len() == 3).then(|| Vec3::new(c[0], c[1], c[2]))
            });
        out.nodes.push(SourceNode {
            name: n
                .name()
                .map_or_else(|| format!("node{}", n.index()), str::to_string),
            parent: parent.get(n.index()).copied().flatten(),
            world: world
                .get(n.index())
                .copied()
                .flatten()
                .unwrap_or(Mat4::IDENTITY),
            tail,
        });
    }

    // Skinned primitives at rest.
    for node in doc.nodes() {
        let (Some(mesh), skin) = (node.mesh(), node.skin()) else {
            continue;
        };
        let mesh_name = mesh.name().unwrap_or("mesh").to_string();
        let Some(skin) = skin else {
            out.warnings
                .push(format!("mesh {mesh_name}: no skin, skipped"));
            continue;
        };
        let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
        let ibms: Vec<Mat4> = match skin.reader(buffer).read_inverse_bind_matrices() {
            Some(it) => it.map(mat).collect(),
            None => vec![Mat4::IDENTITY; joints.len()],
        };
        let skin_mats: Vec<Mat4> = joints
            .iter()
            .zip(&ibms)
            .map(|(&j, ibm)| out.nodes.get(j).map_or(Mat4::IDENTITY, |n| n.world) * *ibm)
            .collect();
        let target_names: Vec<String> = mesh
            .extras()
            .as_ref()
            .and_then(|raw| serde_json::from_str::<serde_json::Value>(raw.get()).ok())
            .and_then(|v| {
                v.get("targetNames")?.as_array().map(|a| {
                    a.iter()
                        .map(|s| s.as_str().unwrap_or("").to_string())
                        .collect()
                })
            })
            .unwrap_or_default();
        for (pi, prim) in mesh.primitives().enumerate() {
            let label = format!("mesh {mesh_name} primitive {pi}");
            if prim.mode() != gltf::mesh::Mode::Triangles {
                out.warnings
                    .push(format!("{label}: not a triangle list, skipped"));
                continue;
            }
            let reader = prim.reader(buffer);
            let Some(positions) = reader.read_positions() else {
                out.warnings.push(format!("{label}: no POSITION, skipped"));
                continue;
            };
            let positions: Vec<Vec3> = positions.map(Vec3::from).collect();
            let n = positions.len();
            let normals: Vec<Vec3> = match reader.read_normals() {
                Some(it) => it.map(Vec3::from).collect(),
                None => vec![Vec3::Y; n],
            };
            let uvs: Vec<Vec2> = match reader.read_tex_coords(0) {
                Some(it) => it.into_f32().map(Vec2::from).collect(),
                None => vec![Vec2::ZERO; n],
            };
            let (Some(jr), Some(wr)) = (reader.read_joints(0), reader.read_weights(0)) else {
                out.warnings
                    .push(format!("{label}: no JOINTS_0/WEIGHTS_0, skipped"));
                continue;
            };
            let js: Vec<[u16; 4]> = jr.into_u16().collect();
            let ws: Vec<[f32; 4]> = wr.into_f32().collect();
            if normals.len() != n || uvs.len() != n || js.len() != n || ws.len() != n {
                return Err(ImportError::Malformed(format!(
                    "{label}: attribute counts differ from POSITION's {n}"
                )));
            }
            let triangles: Vec<[u32; 3]> = match reader.read_indices() {
                Some(it) => {
                    let idx: Vec<u32> = it.into_u32().collect();
                    idx.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
                }
                None => (0..n as u32 / 3)
                    .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
                    .collect(),
            };
            if let Some(bad) = triangles.iter().flatten().find(|&&i| i as usize >= n) {
                return Err(ImportError::Malformed(format!(
                    "{label}: index {bad} ≥ vertex count {n}"
                )));
            }
            let mut links = Vec::with_capacity(n);
            let mut rest = Vec::with_capacity(n);
            let mut rest_n = Vec::with_capacity(n);
            let mut blend3 = Vec::with_capacity(n);
            for v in 0..n {
                let (j4, w4) = (js[v], ws[v]);
                let mut l: Vec<(usize, f32)> = Vec::with_capacity(4);
                let mut m = Mat4::ZERO;
                let mut total = 0.0;
                for (j, w) in j4.iter().zip(w4) {
                    if w <= 0.0 {
                        continue;
                    }
                    let (Some(&node), Some(sm)) =
                        (joints.get(*j as usize), skin_mats.get(*j as usize))
                    else {
                        return Err(ImportError::Malformed(format!(
                            "{label} vertex {v}: joint {j} not in the skin's {} joints",
                            joints.len()
                        )));
                    };
                    l.push((node, w));
                    m += *sm * w;
                    total += w;
                }
                if total <= 0.0 {
                    return Err(ImportError::Malformed(format!(
                        "{label} vertex {v}: all skin weights are zero"
                    )));
                }
                m *= 1.0 / total;
                for x in &mut l {
                    x.1 /= total;
                }
                let m3 = Mat3::from_mat4(m);
                rest.push(m.transform_point3(positions[v]));
                rest_n.push((m3 * normals[v]).normalize_or(Vec3::Y));
                blend3.push(m3);
                links.push(l);
            }
            let mut morphs = Vec::new();
            for (ti, (tp, _, _)) in reader.read_morph_targets().enumerate() {
                let name = target_names
                    .get(ti)
                    .filter(|s| !s.is_empty())
                    .cloned()
                    .unwrap_or_else(|| format!("target{ti}"));
                let Some(tp) = tp else { continue };
                let deltas: Vec<Vec3> = tp
                    .map(Vec3::from)
                    .zip(&blend3)
                    .map(|(d, m3)| *m3 * d)
                    .collect();
                if deltas.len() != n {
                    return Err(ImportError::Malformed(format!(
                        "{label}: morph target {name} has {} deltas for {n} vertices",
                        deltas.len()
                    )));
                }
                morphs.push((name, deltas));
            }
            out.primitives.push(Primitive {
                mesh: mesh_name.clone(),
                positions: rest,
                normals: rest_n,
                uvs,
                links,
                triangles,
                morphs,
            });
        }
    }

    // Base-colour texture of the first material that has one (PNG only).
    let image = doc
        .materials()
        .find_map(|m| m.pbr_metallic_roughness().base_color_texture())
        .map(|t| t.texture().source())
        .or_else(|| doc.images().next());
    if let Some(img) = image
        && let gltf::image::Source::View { view, mime_type } = img.source()
    {
        if mime_type != "image/png" {
            out.warnings
                .push(format!("texture is {mime_type}, only PNG is imported"));
        } else if let Some(data) = buffer(view.buffer()) {
            out.texture_png = data
                .get(view.offset()..view.offset() + view.length())
                .map(<[u8]>::to_vec);
        }
    }
    out.vrm_bones = vrm_bones(bytes);
    Ok(out)
}

/// The VRM humanoid table from the glb's JSON chunk: VRM 0 (`extensions.VRM.humanoid.
/// humanBones[{bone, node}]`) or VRM 1 (`extensions.VRMC_vrm.humanoid.humanBones{name:
/// {node}}`). Empty when absent.
fn vrm_bones(bytes: &[u8]) -> HashMap<String, usize> {
    let mut out = HashMap::new();
    let json = (|| {
        let len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
        if bytes.get(16..20)? != b"JSON" {
            return None;
        }
        serde_json::from_slice::<serde_json::Value>(bytes.get(20..20usize.checked_add(len)?)?).ok()
    })();
    let Some(ext) = json.as_ref().and_then(|j| j.get("extensions")) else {
        return out;
    };
    if let Some(list) = ext
        .pointer("/VRM/humanoid/humanBones")
        .and_then(|v| v.as_array())
    {
        for b in list {
            if let (Some(name), Some(node)) = (
                b.get("bone").and_then(|v| v.as_str()),
                b.get("node").and_then(|v| v.as_u64()),
            ) {
                out.insert(name.to_string(), node as usize);
            }
        }
    }
    if let Some(map) = ext
        .pointer("/VRMC_vrm/humanoid/humanBones")
        .and_then(|v| v.as_object())
    {
        for (name, b) in map {
            if let Some(node) = b.get("node").and_then(|v| v.as_u64()) {
                out.insert(name.clone(), node as usize);
            }
        }
    }
    out
}
