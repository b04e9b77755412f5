//! Import of the CC0 default glb: the ARP skinning of the result gives back the glb's rest
//! mesh and morphs, the skeleton follows the CAS frame conventions, and a rig that lacks a
//! required bone is refused with its name.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use glam::{Quat, Vec3};
use signcast_avatar::import::{self, ImportError, ImportOptions, Mapping, source};
use signcast_avatar::skinning;

fn glb() -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars/default-source/avatar.glb"),
    )
    .unwrap()
}

#[test]
fn rest_pose_and_morphs_come_back_through_the_arp_formulas() {
    let bytes = glb();
    let imported = import::from_glb(&bytes, &ImportOptions::default()).unwrap();
    assert_eq!(
        imported.report.mapping,
        Mapping::MakeHuman,
        "auto picks MakeHuman"
    );
    // Through our own writer and reader.
    let def = signcast_avatar::avatardef::read(&signcast_avatar::avatardef::write(&imported.def))
        .unwrap();
    assert_eq!(def, imported.def);
    let mesh = &def.meshes[0];
    assert!(
        mesh.vertices
            .iter()
            .all(|v| (1..=4).contains(&v.links.len()))
    );

    // The glb's rest positions, independently: node transforms and inverse bind matrices
    // applied by the glTF reader, relative to the root joint.
    let src = source::read(&bytes).unwrap();
    let root = src
        .nodes
        .iter()
        .find(|n| n.name == "root")
        .unwrap()
        .world
        .w_axis
        .truncate();
    let glb: Vec<(Vec3, Vec3)> = src
        .primitives
        .iter()
        .flat_map(|p| {
            p.positions
                .iter()
                .zip(&p.normals)
                .map(|(q, n)| (*q - root, *n))
        })
        .collect();
    let rest = import::rest_points(&def);
    // One rest position per GL vertex: points, then seam duplicates.
    assert_eq!(rest.len(), glb.len());
    let points = mesh.vertices.len();
    // A glb vertex that repeats an earlier one's position and normal (a UV seam) is a seam
    // duplicate; the others are the points, in glb order.
    let mut seen = std::collections::HashSet::new();
    let (mut next_point, mut next_dup) = (0usize, 0usize);
    let mut worst = 0.0f32;
    for (q, n) in &glb {
        let key = [q.x, q.y, q.z, n.x, n.y, n.z].map(f32::to_bits);
        let ours = if seen.insert(key) {
            next_point += 1;
            rest[next_point - 1]
        } else {
            next_dup += 1;
            rest[points + next_dup - 1]
        };
        worst = worst.max((ours - *q).length());
    }
    assert!(worst < 5e-5, "worst rest-pose error {:.4} mm", worst * 1e3);

    // A morph at amount 1 (arp-format §8.2: H = Rw(HEAD)·Rz(−90°)) moves the points as the
    // glb target does.
    let world = skinning::bind_world(&def);
    let h = world[def
        .bone_index(signcast_avatar::avatardef::FourCC::from_name("HEAD"))
        .unwrap()]
    .rotation
        * Quat::from_xyzw(
            0.0,
            0.0,
            -std::f32::consts::FRAC_1_SQRT_2,
            std::f32::consts::FRAC_1_SQRT_2,
        );
    let jawd = mesh.morphs.iter().find(|m| m.name == "jawd").unwrap();
    let body = &src.primitives[0];
    let (_, deltas) = body.morphs.iter().find(|(n, _)| n == "jawd").unwrap();
    let mut checked = 0;
    for e in &jawd.entries {
        let p = e.vertex as usize;
        if p >= body.positions.len() {
            continue;
        }
        // Body points come first and are not welded with anything before them.
        let moved = rest[p] + h * e.offset / 100.0;
        let expect = body.positions[p] - root + deltas[p];
        if (rest[p] - (body.positions[p] - root)).length() < 5e-5 {
            assert!(
                (moved - expect).length() < 1e-4,
                "vertex {p}: {moved} {expect} {} {}",
                rest[p],
                deltas[p]
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn skeleton_frames_follow_the_cas_convention() {
    let imported = import::from_glb(&glb(), &ImportOptions::default()).unwrap();
    let def = &imported.def;
    let world = skinning::bind_world(def);
    let w = |n: &str| {
        world[def
            .bone_index(signcast_avatar::avatardef::FourCC::from_name(n))
            .unwrap()]
    };
    let root = w("ROOT");
    assert!(
        (root.rotation * Vec3::X - Vec3::Y).length() < 1e-5,
        "ROOT +X is up"
    );
    assert!(
        (root.rotation * Vec3::Z - Vec3::Z).length() < 1e-5,
        "ROOT +Z is forward"
    );
    // Every child of a chain sits on its parent's +X axis at the parent's length.
    for (i, b) in def.skeleton.iter().enumerate() {
        let name = b.name.name();
        if [
            "SPI2", "SPI3", "NEC1", "LUPA", "LLRA", "LWRI", "LIF2", "LIF3", "RTH3", "LCLF",
        ]
        .contains(&name.as_str())
        {
            let parent = def.skeleton.iter().find(|p| p.name == b.parent).unwrap();
            assert!(
                (b.translation - Vec3::new(parent.length, 0.0, 0.0)).length() < 1e-3,
                "{name} {i}"
            );
        }
    }
    // Left and right mirror each other: x and z axes mirror, y flips (y = z × x).
    let mirror = |v: Vec3| Vec3::new(-v.x, v.y, v.z);
    for part in [
        "CLR", "UPA", "LRA", "WRI", "TH1", "TH3", "IF1", "MF2", "PF3", "THG", "FOT",
    ] {
        let (l, r) = (w(&format!("L{part}")), w(&format!("R{part}")));
        assert!((l.translation - mirror(r.translation)).length() < 0.01 * 100.0);
        for (axis, sign) in [(Vec3::X, 1.0), (Vec3::Z, 1.0), (Vec3::Y, -1.0)] {
            let (a, b) = (l.rotation * axis, mirror(r.rotation * axis) * sign);
            assert!(a.dot(b) > 0.95, "{part} axis {axis}: {a} vs {b}");
        }
    }
    // Fingers: +Z points to the thumb side (from the little finger towards the index).
    for side in ["L", "R"] {
        let z = w(&format!("{side}MF1")).rotation * Vec3::Z;
        let across = w(&format!("{side}IF1")).translation - w(&format!("{side}PF1")).translation;
        assert!(z.dot(across.normalize()) > 0.8, "{side}");
        // The clavicle's +Z is down, the upper arm's +Z towards the midline.
        assert!((w(&format!("{side}CLR")).rotation * Vec3::Z).y < -0.9);
        let inward = if side == "L" { -1.0 } else { 1.0 };
        assert!((w(&format!("{side}UPA")).rotation * Vec3::Z).x * inward > 0.5);
    }
}

/// The glb with one node renamed in its JSON chunk (same length, so offsets stay valid).
fn renamed(from: &str, to: &str) -> Vec<u8> {
    assert_eq!(from.len(), to.len());
    let mut bytes = glb();
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let json = std::str::from_utf8(&bytes[20..20 + len])
        .unwrap()
        .to_string();
    let needle = format!("\"name\": \"{from}\"");
    let needle = if json.contains(&needle) {
        needle
    } else {
        format!("\"name\":\"{from}\"")
    };
    assert!(json.contains(&needle), "{from} not in the glb");
    let replaced = json.replacen(&needle, &needle.replace(from, to), 1);
    bytes[20..20 + len].copy_from_slice(replaced.as_bytes());
    bytes
}

#[test]
fn a_missing_required_bone_is_an_error_that_names_it() {
    let bytes = renamed("finger2-3.L", "fingerX-3.L");
    let opts = ImportOptions {
        name: "x".into(),
        mapping: Some(Mapping::MakeHuman),
    };
    match import::from_glb(&bytes, &opts).unwrap_err() {
        ImportError::MissingBones { mapping, bones } => {
            assert_eq!(mapping, "makehuman");
            assert_eq!(bones, "LIF3 (finger2-3.L)");
        }
        other => panic!("unexpected {other}"),
    }
    // An optional joint may be missing: no metacarpal, fingers hang from the wrist.
    let bytes = renamed("metacarpal2.R", "metacarpalX.R");
    let imported = import::from_glb(&bytes, &opts).unwrap();
    let def = &imported.def;
    assert!(
        def.bone_index(signcast_avatar::avatardef::FourCC::from_name("RMC3"))
            .is_none()
    );
    let rmf1 = def
        .skeleton
        .iter()
        .find(|b| b.name.name() == "RMF1")
        .unwrap();
    assert_eq!(rmf1.parent.name(), "RWRI");
    // Other conventions find nothing in a MakeHuman rig.
    let err = import::from_glb(
        &glb(),
        &ImportOptions {
            name: "x".into(),
            mapping: Some(Mapping::Mixamo),
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("mixamo") && err.contains("HEAD (Head)"),
        "{err}"
    );
}
