//! The Khronos glTF validator (npm `gltf-validator`, run by `tests/node/gltf-validate.mjs`)
//! must report 0 errors on exports: a small avatar built here (core suite) and every reference
//! avatar (when `$SIGNCAST_REFERENCE` is set). Skips with a message when node or the package
//! is missing. Exports go to a temporary folder, never into the repository.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::{Quat, Vec2, Vec3};
use signcast_avatar::avatardef::{
    self, AvatarDef, Bone, FourCC, Link, Mesh, Morph, MorphEntry, TextureRef, TrSet, Vertex,
};
use signcast_avatar::{gltf_export, texture};
use std::path::{Path, PathBuf};
use std::process::Command;

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/node/gltf-validate.mjs")
}

/// None (with a message) when node or gltf-validator is not installed.
fn validator_available() -> bool {
    let node_ok = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    let pkg = script()
        .with_file_name("node_modules")
        .join("gltf-validator");
    if !node_ok || !pkg.is_dir() {
        println!(
            "node or npm gltf-validator not installed (tests/node/node_modules): skipping glTF validation"
        );
        return false;
    }
    true
}

/// Run the validator on `glb`; returns (exit ok, number of errors, report text).
fn validate(glb: &[u8], name: &str) -> (bool, u64, String) {
    let dir = std::env::temp_dir().join(format!("signcast-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{name}.glb"));
    std::fs::write(&file, glb).unwrap();
    let out = Command::new("node")
        .arg(script())
        .arg(&file)
        .output()
        .unwrap();
    std::fs::remove_file(&file).unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let report: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| {
        panic!(
            "{name}: validator output is not JSON ({e}): {text} {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (
        out.status.success(),
        report["numErrors"].as_u64().unwrap(),
        text,
    )
}

fn tiny_png() -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, 8, 8);
        enc.set_color(png::ColorType::Rgb);
        let mut w = enc.write_header().unwrap();
        w.write_image_data(&[200u8; 8 * 8 * 3]).unwrap();
    }
    out
}

/// A two-bone "finger": a quad strip along the bones, with a seam duplicate, a zero normal,
/// a repeated bone in one vertex, and one morph.
fn small_avatar() -> AvatarDef {
    let link = |bone: &str, x: f32, y: f32, w: f32| Link {
        bone: bone.into(),
        offset: Vec3::new(x, y, 0.0),
        normal: Vec3::Z,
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
    let mut vertices: Vec<Vertex> = (0..6)
        .map(|i| {
            let (x, y) = ((i / 2) as f32, (i % 2) as f32);
            if x < 1.0 {
                Vertex {
                    links: vec![link("ROOT", x, y, 1.0)],
                }
            } else {
                Vertex {
                    links: vec![
                        link("ROOT", x, y, 0.3),
                        link("HEAD", x - 2.0, y, 0.6),
                        link("HEAD", x - 2.0, y, 0.1),
                    ],
                }
            }
        })
        .collect();
    vertices[3].links[0].normal = Vec3::ZERO;
    vertices[3].links[1].normal = Vec3::ZERO;
    vertices[3].links[2].normal = Vec3::ZERO;
    let mut def = AvatarDef {
        skeleton: vec![
            bone(
                "ROOT",
                "",
                Vec3::ZERO,
                Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
            ),
            bone(
                "HEAD",
                "ROOT",
                Vec3::new(2.0, 0.0, 0.0),
                Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
            ),
        ],
        ..AvatarDef::default()
    };
    def.init_pose = def
        .skeleton
        .iter()
        .map(|b| TrSet {
            bone: b.name,
            translation: b.translation,
            rotation: b.rotation,
        })
        .collect();
    def.meshes = vec![Mesh {
        lod_range: 0.0,
        vertices,
        strip: vec![0, 1, 2, 3, 4, 6],
        dup_source: vec![5],
        uvs: (0..7).map(|i| Vec2::new(i as f32 / 7.0, 0.5)).collect(),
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
    def.texture = TextureRef {
        file_name: "skin.png".into(),
        flags: [
            false, false, true, false, false, false, false, false, false, false, false, false,
        ],
        embedded: None,
    };
    def
}

#[test]
fn small_avatar_export_has_no_validator_errors() {
    let def = small_avatar();
    // It is a valid avatardef too.
    assert_eq!(avatardef::read(&avatardef::write(&def)).unwrap(), def);
    if !validator_available() {
        return;
    }
    let opts = gltf_export::ExportOptions {
        metres_per_unit: Some(0.05),
        name: "tiny".into(),
    };
    let glb = gltf_export::to_glb(&def, Some(&tiny_png()), &opts).unwrap();
    let (ok, errors, report) = validate(&glb, "tiny");
    assert_eq!(errors, 0, "{report}");
    assert!(ok, "{report}");
    // Without texture as well.
    let glb = gltf_export::to_glb(&def, None, &opts).unwrap();
    let (_, errors, report) = validate(&glb, "tiny-untextured");
    assert_eq!(errors, 0, "{report}");
}

#[test]
fn validator_reports_a_broken_file() {
    // The harness must be able to fail: a GLB whose JSON is cut short.
    if !validator_available() {
        return;
    }
    let glb = gltf_export::to_glb(&small_avatar(), None, &Default::default()).unwrap();
    let mut broken = glb.clone();
    broken.truncate(40);
    let (ok, errors, _) = validate(&broken, "broken");
    assert!(!ok && errors > 0);
}

#[test]
fn every_reference_avatar_export_has_no_validator_errors() {
    let Some(root) = std::env::var_os("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping glTF validation of the reference avatars");
        return;
    };
    if !validator_available() {
        return;
    }
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(PathBuf::from(root).join("avatars"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("avatardef.jarp").is_file())
        .collect();
    dirs.sort();
    assert_eq!(dirs.len(), 17);
    for dir in &dirs {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let def = avatardef::read(&std::fs::read(dir.join("avatardef.jarp")).unwrap()).unwrap();
        let tex = texture::load(dir, &def.texture).unwrap();
        let glb = gltf_export::to_glb(
            &def,
            Some(&tex.png),
            &gltf_export::ExportOptions {
                metres_per_unit: None,
                name: name.clone(),
            },
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (ok, errors, report) = validate(&glb, &name);
        let parsed: serde_json::Value = serde_json::from_str(&report).unwrap();
        println!(
            "{name}: {} bytes, errors {errors}, warnings {}, infos {}, vertices {}, triangles {}",
            glb.len(),
            parsed["numWarnings"],
            parsed["numInfos"],
            parsed["info"]["totalVertexCount"],
            parsed["info"]["totalTriangleCount"]
        );
        assert_eq!(errors, 0, "{name}: {report}");
        assert!(ok, "{name}");
    }
}
