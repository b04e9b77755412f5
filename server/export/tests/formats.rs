//! The export formats read back by readers we did not write where one is available: a BVH
//! parser from PyPI (`bvh`), the Khronos glTF validator (npm `gltf-validator`) and the `gltf`
//! crate; WebVTT by strict format checks.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::{EulerRot, Quat, Vec2, Vec3};
use signcast_avatar::avatardef::{AvatarDef, Bone, FourCC, Link, Mesh, Morph, MorphEntry, Vertex};
use signcast_avatar::gltf_export::{ExportOptions, to_glb};
use signcast_avatar::skinning;
use signcast_clip::{BoneTrack, Clip, Curve, MorphTrack, SignSpan};
use signcast_export::{to_bvh, to_gltf_with_animation, to_vtt};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("signcast-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// ROOT → SPI1 → HEAD, ROOT → LARM (a branch), with moving rotations and one morph.
fn clip() -> Clip {
    let track = |name: &str, t: Vec3, keys: Vec<Quat>| BoneTrack {
        bone: name.into(),
        rest_translation: t,
        rotation: Curve::new((0..keys.len()).map(|i| i as f32 * 0.5).collect(), keys).unwrap(),
    };
    Clip {
        bones: vec![
            track(
                "ROOT",
                Vec3::new(0.0, 1.0, 0.0),
                vec![Quat::from_rotation_z(1.2); 2],
            ),
            track(
                "SPI1",
                Vec3::new(0.5, 0.0, 0.0),
                vec![
                    Quat::from_rotation_y(0.4),
                    Quat::from_rotation_y(-0.3) * Quat::from_rotation_x(0.8),
                    Quat::from_rotation_z(0.5),
                ],
            ),
            track(
                "HEAD",
                Vec3::new(0.4, 0.1, 0.0),
                vec![Quat::from_rotation_x(0.7), Quat::from_rotation_x(-0.2)],
            ),
            track(
                "LARM",
                Vec3::new(0.2, 0.3, 0.0),
                vec![Quat::IDENTITY, Quat::from_rotation_z(1.0)],
            ),
        ],
        morphs: vec![MorphTrack {
            morph: "jawd".into(),
            weight: Curve::new(vec![0.2, 0.8], vec![0.0, 1.0]).unwrap(),
        }],
        signs: vec![
            SignSpan {
                gloss: "HELLO".into(),
                start: 0.0,
                end: 0.5,
            },
            SignSpan {
                gloss: "you & <me>".into(),
                start: 0.5,
                end: 1.0,
            },
        ],
        duration: 1.0,
    }
}

const PARENTS: [Option<usize>; 4] = [None, Some(0), Some(1), Some(0)];

fn python_has(module: &str) -> bool {
    Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .status()
        .is_ok_and(|s| s.success())
}

#[test]
fn bvh_reads_back_with_a_pypi_parser() {
    let clip = clip();
    let fps = 25.0;
    let text = to_bvh(&clip, &PARENTS, fps).unwrap();
    if !python_has("bvh") {
        println!(
            "python3 with the `bvh` package (pip install bvh) not available: skipping the BVH read-back"
        );
        return;
    }
    let path = tmp("clip.bvh");
    std::fs::write(&path, &text).unwrap();
    // Joint count, frame count, frame time, and SPI1's ZXY angles at frame 10.
    let script = r#"
import sys
from bvh import Bvh
m = Bvh(open(sys.argv[1]).read())
print(len(m.get_joints()), m.nframes, m.frame_time)
print(' '.join(str(v) for v in m.frame_joint_channels(10, 'SPI1', ['Zrotation', 'Xrotation', 'Yrotation'])))
print(m.joint_parent('HEAD').name.split(' ')[-1], m.joint_parent('LARM').name.split(' ')[-1], ' '.join(str(v) for v in m.joint_offset('HEAD')))
"#;
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "python: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let mut lines = stdout.lines();
    let counts: Vec<f64> = lines
        .next()
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(counts[0] as usize, 4, "joints");
    assert_eq!(counts[1] as usize, clip.frame_count(fps), "frames");
    assert!((counts[2] - 0.04).abs() < 1e-6, "frame time");
    let zxy: Vec<f32> = lines
        .next()
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    let q = Quat::from_euler(
        EulerRot::ZXY,
        zxy[0].to_radians(),
        zxy[1].to_radians(),
        zxy[2].to_radians(),
    );
    let want = clip.sample(10.0 / fps).rotations[1];
    assert!(
        q.angle_between(want) < 1e-4,
        "SPI1 at frame 10: {q} vs {want}"
    );
    let rig: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    assert_eq!(rig[..2], ["SPI1", "ROOT"], "parents of HEAD and LARM");
    let offset: Vec<f32> = rig[2..].iter().map(|v| v.parse().unwrap()).collect();
    assert!(Vec3::from_slice(&offset).distance(clip.bones[2].rest_translation) < 1e-6);
}

#[test]
fn bvh_with_several_roots_gets_one_hierarchy() {
    let text = to_bvh(&clip(), &[None, Some(0), Some(1), None], 10.0).unwrap();
    assert_eq!(text.matches("ROOT ").count(), 1);
    assert!(text.contains("ROOT signcast_root"));
    // 6 root channels + 3 per bone, on every motion line.
    let motion = text.split("Frame Time:").nth(1).unwrap();
    let first = motion.lines().nth(1).unwrap();
    assert_eq!(first.split_whitespace().count(), 6 + 3 * 4);
    assert!(
        to_bvh(&clip(), &[None, Some(2), Some(0), None], 10.0).is_err(),
        "parent after child"
    );
    assert!(to_bvh(&clip(), &[None], 10.0).is_err(), "too few parents");
}

/// A strict reading of the WebVTT subset we write: header, then blank-line separated cues of
/// id, `hh:mm:ss.ttt --> hh:mm:ss.ttt`, one text line.
fn parse_vtt(text: &str) -> Vec<(f64, f64, String)> {
    let body = text.strip_prefix("WEBVTT\n").expect("WEBVTT header");
    let ts = |s: &str| -> f64 {
        let b = s.as_bytes();
        assert_eq!(b.len(), 12, "timestamp {s:?}");
        assert!(
            b[2] == b':' && b[5] == b':' && b[8] == b'.',
            "timestamp {s:?}"
        );
        let n = |r: std::ops::Range<usize>| s[r].parse::<u32>().unwrap() as f64;
        n(0..2) * 3600.0 + n(3..5) * 60.0 + n(6..8) + n(9..12) / 1000.0
    };
    let mut cues = Vec::new();
    for block in body.split("\n\n").filter(|b| !b.trim().is_empty()) {
        let lines: Vec<&str> = block.trim_start_matches('\n').lines().collect();
        assert_eq!(lines.len(), 3, "cue {block:?}");
        assert!(!lines[0].contains("-->"));
        let (a, b) = lines[1].split_once(" --> ").expect("timing line");
        let (start, end) = (ts(a), ts(b));
        assert!(end > start, "{block}");
        assert!(
            !lines[2].contains("-->") && !lines[2].contains('<'),
            "text {:?}",
            lines[2]
        );
        cues.push((start, end, lines[2].to_string()));
    }
    cues
}

#[test]
fn vtt_has_one_cue_per_sign_in_order() {
    let clip = clip();
    let cues = parse_vtt(&to_vtt(&clip));
    assert_eq!(cues.len(), clip.signs.len());
    for ((start, end, text), sign) in cues.iter().zip(&clip.signs) {
        assert!(
            (start - f64::from(sign.start)).abs() < 1e-3
                && (end - f64::from(sign.end)).abs() < 1e-3
        );
        assert!(!text.is_empty());
    }
    assert_eq!(cues[1].2, "you &amp; &lt;me&gt;");
    // An empty or backwards span still gives a valid cue.
    let mut odd = clip.clone();
    odd.signs = vec![SignSpan {
        gloss: String::new(),
        start: 3725.5,
        end: 3725.0,
    }];
    let cues = parse_vtt(&to_vtt(&odd));
    assert_eq!(cues[0].0, 3725.5);
    assert_eq!(cues[0].2, "sign 1");
}

fn bone(name: &str, parent: &str, t: Vec3, r: Quat) -> Bone {
    Bone {
        name: FourCC::from_name(name),
        parent: FourCC::from_name(parent),
        translation: t,
        rotation: r,
        inv_init_rot_x: Quat::IDENTITY,
        length: 0.5,
    }
}

/// The rig of [`clip`] as a tiny skinned avatar, exported with `gltf_export`.
fn avatar_glb() -> Vec<u8> {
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
            bone("LARM", "ROOT", Vec3::new(0.2, 0.3, 0.0), Quat::IDENTITY),
        ],
        ..AvatarDef::default()
    };
    let world = skinning::bind_world(&d);
    let vertices = (0..4)
        .map(|i| {
            let p = Vec3::new(0.1 * i as f32, 1.2 + 0.1 * i as f32, 0.05);
            Vertex {
                links: vec![Link {
                    bone: ["ROOT", "SPI1", "HEAD", "LARM"][i].into(),
                    offset: world[i].rotation.inverse() * (p - world[i].translation),
                    normal: world[i].rotation.inverse() * Vec3::Z,
                    weight: 1.0,
                    dist: 0.0,
                }],
            }
        })
        .collect();
    d.meshes = vec![Mesh {
        lod_range: 0.0,
        vertices,
        strip: vec![0, 1, 2, 3],
        dup_source: vec![],
        uvs: (0..4).map(|i| Vec2::new(0.2 * i as f32, 0.5)).collect(),
        morphs: vec![Morph {
            name: "jawd".into(),
            entries: vec![MorphEntry {
                vertex: 2,
                weight: 1.0,
                offset: Vec3::new(0.0, -0.02, 0.0),
                normal: Vec3::Y,
            }],
        }],
    }];
    to_glb(
        &d,
        None,
        &ExportOptions {
            metres_per_unit: Some(1.0),
            name: "tiny".into(),
        },
    )
    .unwrap()
}

#[test]
fn gltf_animation_has_rotation_and_weight_channels_and_validates() {
    let clip = clip();
    let fps = 25.0;
    let glb = to_gltf_with_animation(&avatar_glb(), &clip, fps).unwrap();

    let (doc, buffers, _) = gltf::import_slice(&glb).unwrap();
    let anim = doc.animations().next().expect("one animation");
    assert_eq!(anim.name(), Some("signcast"));
    let mut rotation_nodes = Vec::new();
    let mut weights = 0;
    for ch in anim.channels() {
        let reader = ch.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let times: Vec<f32> = reader.read_inputs().unwrap().collect();
        assert_eq!(times.len(), clip.frame_count(fps));
        let node = ch.target().node();
        match reader.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Rotations(r) => {
                let values: Vec<[f32; 4]> = r.into_f32().collect();
                let name = node.name().unwrap().to_string();
                let b = clip.bones.iter().position(|t| *t.bone == *name).unwrap();
                let want = clip.sample(times[10]).rotations[b];
                assert!(
                    Quat::from_array(values[10]).angle_between(want) < 1e-5,
                    "{name} at frame 10"
                );
                rotation_nodes.push(name);
            }
            gltf::animation::util::ReadOutputs::MorphTargetWeights(w) => {
                let values: Vec<f32> = w.into_f32().collect();
                assert_eq!(values.len(), times.len(), "one target");
                assert!((values[15] - clip.sample(times[15]).morph_weights[0]).abs() < 1e-6);
                assert!(values.iter().any(|&v| v > 0.5));
                weights += 1;
            }
            _ => panic!("unexpected channel"),
        }
    }
    rotation_nodes.sort();
    assert_eq!(rotation_nodes, ["HEAD", "LARM", "ROOT", "SPI1"]);
    assert_eq!(weights, 1);

    let script = repo().join("tests/node/gltf-validate.mjs");
    let validator = repo().join("tests/node/node_modules/gltf-validator");
    if !validator.exists() || Command::new("node").arg("--version").output().is_err() {
        println!(
            "node or tests/node/node_modules (npm install in tests/node) missing: skipping the Khronos validator"
        );
        return;
    }
    let path = tmp("animated.glb");
    std::fs::write(&path, &glb).unwrap();
    let out = Command::new("node")
        .arg(&script)
        .arg(&path)
        .output()
        .unwrap();
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "validator: {report} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_str(&report).unwrap();
    assert_eq!(summary["numErrors"], 0, "{report}");
}

#[test]
fn a_clip_that_names_nothing_in_the_glb_is_an_error() {
    let mut c = clip();
    for b in &mut c.bones {
        b.bone = format!("X{}", b.bone).into();
    }
    c.morphs.clear();
    assert!(to_gltf_with_animation(&avatar_glb(), &c, 25.0).is_err());
    assert!(to_gltf_with_animation(b"nope", &clip(), 25.0).is_err());
}
