//! The Mixamo and VRM tables on a real rig: the default glb with its bones renamed to those
//! conventions (the GLB rebuilt around the edited JSON) imports to the same joints as the
//! MakeHuman original, auto-detecting the convention.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use signcast_avatar::import::{self, ImportOptions, Mapping};
use signcast_avatar::skinning;

fn glb() -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars/default-source/avatar.glb"),
    )
    .unwrap()
}

/// Rebuilds a GLB with its JSON chunk passed through `edit`.
fn edit_json(bytes: &[u8], edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let mut json: serde_json::Value = serde_json::from_slice(&bytes[20..20 + len]).unwrap();
    let bin = &bytes[20 + len..];
    edit(&mut json);
    let mut text = serde_json::to_vec(&json).unwrap();
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    let total = 12 + 8 + text.len() + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(bin);
    out
}

/// Renames every node that MakeHuman maps to an ARP joint to `target`'s name for it.
fn renamed_to(target: Mapping) -> Vec<u8> {
    edit_json(&glb(), |json| {
        for node in json["nodes"].as_array_mut().unwrap() {
            let Some(name) = node["name"].as_str().map(str::to_string) else {
                continue;
            };
            let arp = signcast_avatar::import::mapping::ARP_JOINTS
                .iter()
                .find(|a| Mapping::MakeHuman.source_name(a).as_deref() == Some(name.as_str()));
            let new = match arp.and_then(|a| target.source_name(a)) {
                Some(n) if target == Mapping::Mixamo => format!("mixamorig:{n}"),
                Some(n) => n,
                // Unmapped bones (and metacarpals, which these rigs lack) get neutral names.
                None => format!("extra_{name}"),
            };
            node["name"] = serde_json::Value::String(new);
        }
    })
}

fn joints(bytes: &[u8], mapping: Option<Mapping>) -> (Mapping, Vec<(String, glam::Vec3)>) {
    let imported = import::from_glb(
        bytes,
        &ImportOptions {
            name: "t".into(),
            mapping,
        },
    )
    .unwrap();
    let world = skinning::bind_world(&imported.def);
    let list = imported
        .def
        .skeleton
        .iter()
        .zip(&world)
        .map(|(b, w)| (b.name.name(), w.translation))
        .collect();
    (imported.report.mapping, list)
}

#[test]
fn mixamo_and_vrm_names_give_the_same_joints() {
    let (_, original) = joints(&glb(), Some(Mapping::MakeHuman));
    for target in [Mapping::Mixamo, Mapping::Vrm1, Mapping::Vrm0] {
        let (found, imported) = joints(&renamed_to(target), None);
        assert_eq!(found, target, "auto-detected convention");
        // No metacarpals in these conventions: the 66-joint family.
        assert_eq!(imported.len(), 66, "{target:?}");
        for (name, pos) in &imported {
            if name.starts_with("EN") {
                continue;
            }
            let (_, orig) = original.iter().find(|(n, _)| n == name).unwrap();
            assert!((*pos - *orig).length() < 1e-3, "{target:?} {name}");
        }
    }
}

#[test]
fn vrm_extension_table_is_used_when_node_names_say_nothing() {
    // VRM 1.0: humanoid bones listed in VRMC_vrm, nodes with arbitrary names.
    let base = renamed_to(Mapping::Vrm1);
    let bytes = edit_json(&base, |json| {
        let mut bones = serde_json::Map::new();
        for (i, node) in json["nodes"].as_array_mut().unwrap().iter_mut().enumerate() {
            let name = node["name"].as_str().unwrap().to_string();
            if !name.starts_with("extra_") {
                bones.insert(name, serde_json::json!({ "node": i }));
            }
            node["name"] = serde_json::Value::String(format!("J_{i}"));
        }
        json["extensions"] = serde_json::json!({
            "VRMC_vrm": { "specVersion": "1.0", "humanoid": { "humanBones": bones } }
        });
    });
    let (found, imported) = joints(&bytes, Some(Mapping::Vrm1));
    assert_eq!(found, Mapping::Vrm1);
    assert_eq!(imported.len(), 66);
}
