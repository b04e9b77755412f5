//! Loading, posing and framing the default avatar on the CPU (no GPU needed).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use glam::{Quat, Vec3};
use signcast_clip::{Clip, Pose};
use signcast_render::{Camera, CameraPreset, RenderError, RenderModel};

#[test]
fn default_avatar_loads_with_its_mesh_skin_and_morphs() {
    let Some(model) = avatar_or_skip("load test") else {
        return;
    };
    // Figures from the avatar's README (avatar_summary.json), not from this crate.
    assert_eq!(model.counts(), (9800, 17916));
    assert_eq!(model.morph_names().len(), 111);
    assert!(model.morph_names().iter().any(|m| m == "jawOpen"));
    assert!(model.morph_names().iter().any(|m| m == "aaa"));
    // Bones answer to their glTF name and to their JASigning name.
    assert_eq!(model.node_index("RWRI"), model.node_index("wrist.R"));
    assert!(model.node_index("RWRI").is_some());
    let (lo, hi) = model.bind_bounds();
    assert!(lo.y.abs() < 0.05, "feet on the floor: {lo}");
    assert!((1.5..2.0).contains(&hi.y), "height {hi}");
}

#[test]
fn a_clip_rotation_replaces_the_local_rotation() {
    let Some(model) = avatar_or_skip("pose test") else {
        return;
    };
    let clip = Clip {
        bones: vec![turn_track(
            model,
            "RLRA",
            &[0.0],
            &[Quat::from_rotation_x(-1.2)],
        )],
        ..still_clip(1.0)
    };
    let binding = model.bind(&clip);
    assert!(binding.unmatched_bones.is_empty());
    let rest = model.rest_world_matrices();
    let mut posed = Vec::new();
    model.world_matrices(&binding, &clip.sample(0.0), &mut posed);
    let elbow = model.node_index("RLRA").unwrap();
    let wrist = model.node_index("RWRI").unwrap();
    let shoulder = model.node_index("RUPA").unwrap();
    let pos = |m: &[glam::Mat4], i: usize| m[i].w_axis.truncate();
    // The elbow stays; the forearm turns by the requested 1.2 rad about the elbow.
    assert!(pos(&rest, elbow).distance(pos(&posed, elbow)) < 1e-5);
    assert!(pos(&rest, shoulder).distance(pos(&posed, shoulder)) < 1e-5);
    let before = pos(&rest, wrist) - pos(&rest, elbow);
    let after = pos(&posed, wrist) - pos(&posed, elbow);
    assert!((before.length() - after.length()).abs() < 1e-5);
    let expected = Quat::from_rotation_x(-1.2) * before;
    assert!(after.distance(expected) < 1e-4, "{after} vs {expected}");
    // Bending the elbow forward raises the hand.
    assert!(after.y > before.y + 0.1, "{after} vs {before}");
    // An unknown bone is reported and ignored.
    let stray = Clip {
        bones: vec![turn_track(model, "RLRA", &[0.0], &[Quat::IDENTITY])],
        ..still_clip(1.0)
    };
    let mut stray = stray;
    stray.bones[0].bone = "XXXX".into();
    let b = model.bind(&stray);
    assert_eq!(b.unmatched_bones, vec!["XXXX".to_string()]);
    let mut m = Vec::new();
    model.world_matrices(&b, &stray.sample(0.0), &mut m);
    assert_eq!(m, rest);
}

/// Signing-space arm motions: wrists and hands stay inside the upper-body frame in every
/// frame, at the video sizes the service renders.
#[test]
fn hands_stay_in_view_with_the_upper_body_camera() {
    let Some(model) = avatar_or_skip("hands-in-view test") else {
        return;
    };
    let bones = ["RWRI", "LWRI", "RMF1", "LMF1", "RMF3", "LMF3"];
    let ids: Vec<usize> = bones.iter().map(|b| model.node_index(b).unwrap()).collect();
    // (shoulder sideways, shoulder forward, elbow bend) in radians, right arm; mirrored for
    // the left arm. Rest, hands in front of the chest, at the chin, at the forehead, out to
    // the side, reaching forward, across the body, and raised to the side.
    let motions: [(f32, f32, f32); 8] = [
        (0.0, 0.0, 0.0),
        (0.2, 0.5, 1.6),
        (0.3, 0.9, 2.2),
        (0.5, 1.2, 2.4),
        (0.6, 0.0, 0.6),
        (0.0, 1.4, 0.2),
        (-0.2, 0.7, 1.9),
        (0.7, 0.6, 1.4),
    ];
    let times: Vec<f32> = (0..motions.len()).map(|i| i as f32 * 0.5).collect();
    let turns = |side: f32, elbow: bool| -> Vec<Quat> {
        motions
            .iter()
            .map(|(s, f, e)| {
                if elbow {
                    Quat::from_rotation_x(-e)
                } else {
                    Quat::from_rotation_z(-side * s) * Quat::from_rotation_x(-f)
                }
            })
            .collect()
    };
    let clip = Clip {
        bones: vec![
            turn_track(model, "RUPA", &times, &turns(1.0, false)),
            turn_track(model, "RLRA", &times, &turns(1.0, true)),
            turn_track(model, "LUPA", &times, &turns(-1.0, false)),
            turn_track(model, "LLRA", &times, &turns(-1.0, true)),
        ],
        ..still_clip(*times.last().unwrap())
    };
    let binding = model.bind(&clip);
    let mut world = Vec::new();
    for (w, h) in [(1280u32, 720u32), (640, 360), (512, 512), (720, 1280)] {
        let view = model.camera_view(
            &Camera::Preset(CameraPreset::UpperBody),
            w as f32 / h as f32,
        );
        let mut frames = 0;
        for frame in clip.frames(25.0) {
            model.world_matrices(&binding, &frame.pose, &mut world);
            for (b, i) in bones.iter().zip(&ids) {
                let p = world[*i].w_axis.truncate();
                let px = view.project(p, w, h).unwrap();
                assert!(
                    px.x >= 0.0 && px.x < w as f32 && px.y >= 0.0 && px.y < h as f32,
                    "{w}x{h} frame {} ({:.2} s): {b} at {p} projects to {px}, outside",
                    frame.index,
                    frame.time
                );
            }
            frames += 1;
        }
        assert_eq!(frames, clip.frame_count(25.0));
    }
}

#[test]
fn presets_frame_what_they_name() {
    let Some(model) = avatar_or_skip("preset test") else {
        return;
    };
    let rest = model.rest_world_matrices();
    let at = |name: &str| rest[model.node_index(name).unwrap()].w_axis.truncate();
    let inside = |camera: CameraPreset, p: Vec3| {
        let v = model.camera_view(&Camera::Preset(camera), 16.0 / 9.0);
        let px = v.project(p, 1280, 720).unwrap();
        px.x >= 0.0 && px.x < 1280.0 && px.y >= 0.0 && px.y < 720.0
    };
    let (lo, hi) = model.bind_bounds();
    let top_of_head = Vec3::new(0.0, hi.y, at("HEAD").z);
    let feet = Vec3::new(at("LFOT").x, lo.y, at("LFOT").z);
    assert!(inside(CameraPreset::Face, top_of_head) && inside(CameraPreset::Face, at("HEAD")));
    assert!(!inside(CameraPreset::Face, at("RWRI")));
    assert!(
        inside(CameraPreset::UpperBody, top_of_head) && inside(CameraPreset::UpperBody, at("ROOT"))
    );
    assert!(!inside(CameraPreset::UpperBody, feet));
    assert!(inside(CameraPreset::FullBody, feet) && inside(CameraPreset::FullBody, top_of_head));
    assert!("upper-body".parse::<CameraPreset>().unwrap() == CameraPreset::UpperBody);
    assert!(matches!(
        "sideways".parse::<CameraPreset>(),
        Err(RenderError::Settings(_))
    ));
}

#[test]
fn corrupt_glbs_are_errors_not_panics() {
    let Some(path) = default_avatar_path() else {
        eprintln!("default avatar glb not found: skipping corrupt-glb test");
        return;
    };
    let good = std::fs::read(path).unwrap();
    let mut cases: Vec<Vec<u8>> = vec![
        good[..good.len() / 2].to_vec(),
        good[..100].to_vec(),
        b"glTF\x02\x00\x00\x00".to_vec(),
    ];
    // Break the JSON chunk in a few places, and the declared lengths.
    for at in [30usize, 200, 5000] {
        let mut b = good.clone();
        b[20 + at] = 0x01;
        cases.push(b);
    }
    let mut b = good.clone();
    b[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
    cases.push(b);
    for (i, bytes) in cases.iter().enumerate() {
        match RenderModel::from_glb(bytes) {
            Err(RenderError::Model(msg)) => assert!(!msg.is_empty()),
            Err(e) => panic!("case {i}: unexpected error kind {e}"),
            Ok(_) => panic!("case {i}: a corrupt glb loaded"),
        }
    }
    // A pose with NaN or zero quaternions leaves those bones at rest instead of poisoning
    // the matrices.
    let model = RenderModel::from_glb(&good).unwrap();
    let clip = Clip {
        bones: vec![turn_track(&model, "RLRA", &[0.0], &[Quat::IDENTITY])],
        ..still_clip(1.0)
    };
    let binding = model.bind(&clip);
    let mut world = Vec::new();
    for q in [
        Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0),
        Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
    ] {
        let pose = Pose {
            rotations: vec![q],
            morph_weights: vec![],
        };
        model.world_matrices(&binding, &pose, &mut world);
        assert!(world.iter().all(|m| m.is_finite()));
    }
}
