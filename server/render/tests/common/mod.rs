//! Shared by the integration tests: the default avatar, a shared renderer, clip builders.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

use glam::{Quat, Vec3};
use signcast_clip::{BoneTrack, Clip, Curve};
use signcast_render::{RenderModel, RenderOptions, Renderer};

/// The CC0 default avatar: `$SIGNCAST_DEFAULT_AVATAR`, the copy shipped in `avatars/`, or the
/// one in `shared/` beside the repository.
pub fn default_avatar_path() -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let candidates = [
        std::env::var_os("SIGNCAST_DEFAULT_AVATAR").map(PathBuf::from),
        Some(root.join("avatars/default-source/avatar.glb")),
        Some(root.join("../shared/assets/default-avatar/avatar.glb")),
    ];
    candidates.into_iter().flatten().find(|p| p.is_file())
}

pub fn default_avatar() -> Option<&'static RenderModel> {
    static MODEL: OnceLock<Option<RenderModel>> = OnceLock::new();
    MODEL
        .get_or_init(|| {
            let path = default_avatar_path()?;
            let bytes = std::fs::read(&path).unwrap();
            Some(RenderModel::from_glb(&bytes).expect("the default avatar loads"))
        })
        .as_ref()
}

/// The default avatar, or a skip message.
pub fn avatar_or_skip(test: &str) -> Option<&'static RenderModel> {
    let m = default_avatar();
    if m.is_none() {
        eprintln!("default avatar glb not found (set SIGNCAST_DEFAULT_AVATAR): skipping {test}");
    }
    m
}

/// One renderer for the whole test binary (opening lavapipe and compiling shaders is slow),
/// or `None` with a skip message when the machine has no Vulkan driver.
pub fn renderer_or_skip(test: &str) -> Option<std::sync::MutexGuard<'static, Renderer>> {
    static RENDERER: OnceLock<Option<Mutex<Renderer>>> = OnceLock::new();
    let r = RENDERER.get_or_init(|| match Renderer::new(&RenderOptions::default()) {
        Ok(r) => Some(Mutex::new(r)),
        Err(e) => {
            assert!(e.is_no_gpu(), "unexpected renderer error: {e}");
            eprintln!("{e}");
            None
        }
    });
    match r {
        Some(m) => Some(m.lock().unwrap_or_else(|p| p.into_inner())),
        None => {
            eprintln!("no Vulkan adapter: skipping {test}");
            None
        }
    }
}

/// A clip holding no tracks: every bone at rest.
pub fn still_clip(duration: f32) -> Clip {
    Clip {
        bones: vec![],
        morphs: vec![],
        signs: vec![],
        duration,
    }
}

/// A bone track through world-axis turns (about the joint, parents at rest) at `times`.
pub fn turn_track(model: &RenderModel, bone: &str, times: &[f32], turns: &[Quat]) -> BoneTrack {
    let values = turns
        .iter()
        .map(|q| model.local_rotation_turned(bone, *q).unwrap())
        .collect();
    BoneTrack {
        bone: bone.into(),
        rest_translation: Vec3::ZERO,
        rotation: Curve::new(times.to_vec(), values).unwrap(),
    }
}

/// Both arms rise from rest (sideways and forward) while the elbows bend, over `duration`.
pub fn arm_raise_clip(model: &RenderModel, duration: f32) -> Clip {
    let t = [0.0, duration * 0.5, duration];
    let raise =
        |side: f32, s: f32| Quat::from_rotation_z(side * 1.0 * s) * Quat::from_rotation_x(-0.6 * s);
    Clip {
        bones: vec![
            turn_track(
                model,
                "RUPA",
                &t,
                &[Quat::IDENTITY, raise(-1.0, 0.6), raise(-1.0, 1.0)],
            ),
            turn_track(
                model,
                "LUPA",
                &t,
                &[Quat::IDENTITY, raise(1.0, 0.5), raise(1.0, 0.9)],
            ),
            turn_track(
                model,
                "RLRA",
                &t,
                &[
                    Quat::IDENTITY,
                    Quat::from_rotation_x(-1.0),
                    Quat::from_rotation_x(-1.8),
                ],
            ),
            turn_track(
                model,
                "LLRA",
                &t,
                &[
                    Quat::IDENTITY,
                    Quat::from_rotation_x(-0.8),
                    Quat::from_rotation_x(-1.5),
                ],
            ),
        ],
        morphs: vec![],
        signs: vec![],
        duration,
    }
}

/// Mean absolute difference per channel, 0..=255.
pub fn mean_abs_diff(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let sum: u64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| u64::from(x.abs_diff(*y)))
        .sum();
    sum as f64 / a.len().max(1) as f64
}

/// A scratch folder unique to this test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "signcast-render-test-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn have(tool: &str) -> bool {
    std::process::Command::new(tool)
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success())
}
