//! A glb avatar with a clip added as a glTF animation: one LINEAR rotation channel per clip
//! bone that names a node (the rig contract: joint nodes are named by their 4-character code
//! and take the full local rotation), and one weights channel per mesh node whose morph
//! targets (`extras.targetNames`) the clip drives. Frames are sampled at `fps`.

use serde_json::{Value, json};
use signcast_clip::{Clip, Pose};

use crate::ExportError;

const FLOAT: u32 = 5126;

/// Add `clip` to the avatar `glb` as an animation named `signcast`, sampled at `fps`.
///
/// # Errors
/// [`ExportError::Glb`] when `glb` is not a binary glTF or is too large once extended,
/// [`ExportError::NothingToAnimate`] when no clip bone or morph matches the file,
/// [`ExportError::FrameRate`] for a non-positive fps.
pub fn to_gltf_with_animation(glb: &[u8], clip: &Clip, fps: f32) -> Result<Vec<u8>, ExportError> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(ExportError::FrameRate(fps));
    }
    let parsed = gltf::Glb::from_slice(glb)
        .map_err(|e| ExportError::Glb(format!("not a binary glTF: {e}")))?;
    let mut doc: Value = serde_json::from_slice(&parsed.json)
        .map_err(|e| ExportError::Glb(format!("JSON chunk: {e}")))?;
    let mut bin: Vec<u8> = parsed.bin.map(|b| b.into_owned()).unwrap_or_default();

    // Sample every frame once.
    let mut times = Vec::new();
    let mut poses = Vec::new();
    let mut pose = Pose::default();
    let mut frames = clip.frames(fps);
    while let Some((_, t)) = frames.next_into(&mut pose) {
        times.push(t);
        poses.push(pose.clone());
    }

    let node_names: Vec<String> = doc["nodes"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|n| n["name"].as_str().unwrap_or_default().to_string())
                .collect()
        })
        .unwrap_or_default();
    let bone_nodes: Vec<(usize, usize)> = clip
        .bones
        .iter()
        .enumerate()
        .filter_map(|(b, track)| {
            node_names
                .iter()
                .position(|n| **n == *track.bone)
                .map(|n| (b, n))
        })
        .collect();
    // Mesh nodes whose targets the clip drives: (node, per target the clip morph or None).
    let mut morph_nodes: Vec<(usize, Vec<Option<usize>>)> = Vec::new();
    if let Some(nodes) = doc["nodes"].as_array() {
        for (ni, node) in nodes.iter().enumerate() {
            let Some(mesh) = node["mesh"]
                .as_u64()
                .and_then(|m| doc["meshes"].get(m as usize))
            else {
                continue;
            };
            let count = mesh["primitives"][0]["targets"]
                .as_array()
                .map_or(0, Vec::len);
            if count == 0 {
                continue;
            }
            let names = mesh["extras"]["targetNames"].as_array();
            let map: Vec<Option<usize>> = (0..count)
                .map(|t| {
                    let name = names.and_then(|n| n.get(t)).and_then(Value::as_str)?;
                    clip.morphs.iter().position(|m| &*m.morph == name)
                })
                .collect();
            if map.iter().any(Option::is_some) {
                morph_nodes.push((ni, map));
            }
        }
    }
    if bone_nodes.is_empty() && morph_nodes.is_empty() {
        return Err(ExportError::NothingToAnimate);
    }

    let mut accessors = take_array(&mut doc, "accessors");
    let mut views = take_array(&mut doc, "bufferViews");
    let mut add = |bin: &mut Vec<u8>,
                   values: &[f32],
                   kind: &str,
                   count: usize,
                   minmax: Option<(f32, f32)>| {
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let offset = bin.len();
        for v in values {
            bin.extend_from_slice(&v.to_le_bytes());
        }
        views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": values.len() * 4}));
        let mut acc = json!({"bufferView": views.len() - 1, "componentType": FLOAT, "count": count, "type": kind});
        if let Some((lo, hi)) = minmax {
            acc["min"] = json!([lo]);
            acc["max"] = json!([hi]);
        }
        accessors.push(acc);
        accessors.len() - 1
    };

    let first = times.first().copied().unwrap_or(0.0);
    let last = times.last().copied().unwrap_or(0.0);
    let input = add(&mut bin, &times, "SCALAR", times.len(), Some((first, last)));
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    for &(bone, node) in &bone_nodes {
        let values: Vec<f32> = poses
            .iter()
            .flat_map(|p| {
                let q = p
                    .rotations
                    .get(bone)
                    .copied()
                    .unwrap_or_default()
                    .normalize();
                // Same hemisphere as the previous key is not needed for LINEAR (slerp takes the
                // short way), but a normalised quaternion is required by the spec.
                q.to_array()
            })
            .collect();
        let output = add(&mut bin, &values, "VEC4", poses.len(), None);
        samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        channels.push(
            json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": "rotation"}}),
        );
    }
    for (node, map) in &morph_nodes {
        let values: Vec<f32> = poses
            .iter()
            .flat_map(|p| {
                map.iter().map(|m| {
                    m.and_then(|m| p.morph_weights.get(m))
                        .copied()
                        .unwrap_or(0.0)
                })
            })
            .collect();
        let output = add(&mut bin, &values, "SCALAR", values.len(), None);
        samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        channels.push(
            json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": "weights"}}),
        );
    }
    doc["accessors"] = Value::Array(accessors);
    doc["bufferViews"] = Value::Array(views);
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    match doc["buffers"].as_array_mut() {
        Some(buffers) if !buffers.is_empty() => {
            if let Some(b) = buffers.get_mut(0) {
                b["byteLength"] = json!(bin.len());
            }
        }
        _ => doc["buffers"] = json!([{"byteLength": bin.len()}]),
    }
    let animation = json!({"name": "signcast", "samplers": samplers, "channels": channels});
    match doc["animations"].as_array_mut() {
        Some(a) => a.push(animation),
        None => doc["animations"] = json!([animation]),
    }
    write_glb(&doc, &bin)
}

fn take_array(doc: &mut Value, key: &str) -> Vec<Value> {
    match doc.get_mut(key).map(Value::take) {
        Some(Value::Array(a)) => a,
        _ => Vec::new(),
    }
}

fn write_glb(doc: &Value, bin: &[u8]) -> Result<Vec<u8>, ExportError> {
    let mut json = serde_json::to_vec(doc).map_err(|e| ExportError::Glb(e.to_string()))?;
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let len32 = |n: usize| {
        u32::try_from(n)
            .map_err(|_| ExportError::Glb(format!("{total} bytes: too large for a glb")))
    };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&len32(total)?.to_le_bytes());
    out.extend_from_slice(&len32(json.len())?.to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&len32(bin.len())?.to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    Ok(out)
}
