//! Skinned positions from the client (glb → glTF skinning) against an independent computation:
//! forward kinematics of the rig and `signcast-avatar`'s rest-pose skinning formula
//! (`Σ wᵢ (Rw⊗offsetᵢ + Tw)` over each vertex's bone-local links), on a small avatar built here
//! and exported with `gltf_export`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::{Quat, Vec2, Vec3};
use signcast_avatar::avatardef::{AvatarDef, Bone, FourCC, Link, Mesh, Morph, MorphEntry, Vertex};
use signcast_avatar::gltf_export::{ExportOptions, to_glb};
use signcast_avatar::skinning::{self, Rigid};
use signcast_client::Model;

fn bone(name: &str, parent: &str, t: Vec3, r: Quat) -> Bone {
    Bone {
        name: FourCC::from_name(name),
        parent: FourCC::from_name(parent),
        translation: t,
        rotation: r,
        inv_init_rot_x: Quat::IDENTITY,
        length: 2.0,
    }
}

/// Three bones in a chain, 8 vertices with 1–3 consistent links (each link's bone-local offset
/// is the same bind-pose point: the case in which glTF's one-bind-position blend equals the
/// per-link blend in every pose), one seam duplicate, one morph.
fn avatar() -> AvatarDef {
    let mut d = AvatarDef {
        skeleton: vec![
            bone(
                "ROOT",
                "",
                Vec3::new(0.0, 1.0, 0.0),
                Quat::from_rotation_z(1.2),
            ),
            bone(
                "SPI1",
                "ROOT",
                Vec3::new(0.5, 0.0, 0.0),
                Quat::from_rotation_y(0.4),
            ),
            bone(
                "HEAD",
                "SPI1",
                Vec3::new(0.4, 0.1, 0.0),
                Quat::from_rotation_x(0.7),
            ),
        ],
        ..AvatarDef::default()
    };
    let world = skinning::bind_world(&d);
    let weights: [&[(usize, f32)]; 4] = [
        &[(0, 1.0)],
        &[(0, 0.5), (1, 0.5)],
        &[(0, 0.2), (1, 0.3), (2, 0.5)],
        &[(2, 1.0)],
    ];
    let names = ["ROOT", "SPI1", "HEAD"];
    let vertices = (0..8)
        .map(|i| {
            let p = Vec3::new(
                (i % 2) as f32 * 0.3 - 0.1,
                1.0 + (i / 2) as f32 * 0.25,
                0.05 * i as f32,
            );
            let links = weights[i / 2]
                .iter()
                .map(|&(b, w)| Link {
                    bone: names[b].into(),
                    offset: world[b].rotation.inverse() * (p - world[b].translation),
                    normal: world[b].rotation.inverse() * Vec3::new(0.0, 0.6, 0.8),
                    weight: w,
                    dist: 0.0,
                })
                .collect();
            Vertex { links }
        })
        .collect();
    d.meshes = vec![Mesh {
        lod_range: 0.0,
        vertices,
        strip: vec![0, 1, 2, 3, 4, 5, 6, 7, 8],
        dup_source: vec![7],
        uvs: (0..9).map(|i| Vec2::new(0.1 * i as f32, 0.25)).collect(),
        morphs: vec![Morph {
            name: "jawd".into(),
            entries: vec![
                MorphEntry {
                    vertex: 5,
                    weight: 1.0,
                    offset: Vec3::new(0.0, -0.05, 0.02),
                    normal: Vec3::Y,
                },
                MorphEntry {
                    vertex: 7,
                    weight: 1.0,
                    offset: Vec3::new(0.03, 0.0, 0.0),
                    normal: Vec3::Y,
                },
            ],
        }],
    }];
    d
}

fn posed_rotations() -> Vec<Quat> {
    vec![
        Quat::from_rotation_z(1.2) * Quat::from_rotation_x(0.3),
        Quat::from_rotation_y(-0.4) * Quat::from_rotation_z(0.9),
        Quat::from_rotation_x(-0.5) * Quat::from_rotation_y(0.2),
    ]
}

fn posed_world(def: &AvatarDef, rotations: &[Quat]) -> Vec<Rigid> {
    let locals: Vec<Rigid> = def
        .skeleton
        .iter()
        .zip(rotations)
        .map(|(b, &r)| Rigid {
            rotation: r,
            translation: b.translation,
        })
        .collect();
    skinning::world_transforms(&locals, &def.parent_indices())
}

fn glb(def: &AvatarDef) -> Vec<u8> {
    to_glb(
        def,
        None,
        &ExportOptions {
            metres_per_unit: Some(1.0),
            name: "test".into(),
        },
    )
    .unwrap()
}

#[test]
fn skinned_positions_and_normals_equal_forward_kinematics() {
    let def = avatar();
    let model = Model::from_glb(&glb(&def)).unwrap();
    assert_eq!(model.vertex_count(), 9);
    let names: Vec<String> = ["ROOT", "SPI1", "HEAD"].map(String::from).to_vec();
    let binding = model.bind(&names, &[]);
    assert_eq!(binding.bound_bones(), 3);

    let rotations = posed_rotations();
    let mut skinner = model.skinner();
    skinner.set_pose(&binding, &rotations, &[]);
    let got = skinner.skin().clone();

    let world = posed_world(&def, &rotations);
    let want = skinning::skin(&def.meshes[0], &skinning::bone_lookup(&def), &world).unwrap();
    let rest = skinning::rest_pose(&def, 0).unwrap();
    for i in 0..9 {
        assert!(
            got.positions[i].distance(want.positions[i]) < 1e-5,
            "vertex {i}: {} vs {}",
            got.positions[i],
            want.positions[i]
        );
        assert!(
            got.normals[i].distance(want.normals[i]) < 1e-4,
            "normal {i}"
        );
    }
    // The pose really moved the mesh (so the comparison above means something).
    assert!(got.positions[7].distance(rest.positions[7]) > 0.05);
}

#[test]
fn morph_targets_move_vertices_before_skinning() {
    let def = avatar();
    let model = Model::from_glb(&glb(&def)).unwrap();
    assert_eq!(model.morph_names(), ["jawd"]);
    let names: Vec<String> = ["ROOT", "SPI1", "HEAD"].map(String::from).to_vec();
    let binding = model.bind(&names, &["jawd".to_string()]);
    assert_eq!(binding.bound_morphs(), 1);
    let rotations = posed_rotations();
    let amount = 0.7;
    let mut skinner = model.skinner();
    skinner.set_pose(&binding, &rotations, &[amount]);
    let got = skinner.skin().clone();

    // Independently: the morph offset is given in the bind head frame Rw(HEAD)·Rz(−90°)
    // (arp-format §8.2); posed, each link carries it with its bone's rotation change.
    let bind = skinning::bind_world(&def);
    let posed = posed_world(&def, &rotations);
    let unmorphed = skinning::skin(&def.meshes[0], &skinning::bone_lookup(&def), &posed).unwrap();
    let h = skinning::morph_frame(&def, &bind);
    let lookup = skinning::bone_lookup(&def);
    let mesh = &def.meshes[0];
    // GL vertex 8 is the seam duplicate of point 7 and moves with it.
    for (gl, entry) in [(5usize, 0usize), (7, 1), (8, 1)] {
        let point = if gl == 8 { 7 } else { gl };
        let d = h * mesh.morphs[0].entries[entry].offset * def.scale;
        let mut moved = Vec3::ZERO;
        for l in &mesh.vertices[point].links {
            let b = lookup[&FourCC::from_name(&l.bone)];
            moved += l.weight * (posed[b].rotation * bind[b].rotation.inverse() * d);
        }
        let want = unmorphed.positions[gl] + amount * moved;
        assert!(
            got.positions[gl].distance(want) < 1e-5,
            "vertex {gl}: {} vs {want}",
            got.positions[gl]
        );
        assert!(got.positions[gl].distance(unmorphed.positions[gl]) > 0.01);
    }
    // Vertices the morph does not touch are where plain skinning puts them.
    assert!(got.positions[0].distance(unmorphed.positions[0]) < 1e-5);
}

#[test]
fn a_file_that_is_not_gltf_is_an_error() {
    assert!(Model::from_glb(b"not a glb at all").is_err());
}
