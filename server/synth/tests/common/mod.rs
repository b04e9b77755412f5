//! What the synthesis tests on the built-in test skeleton share.
// Each test file uses its own part of this.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use glam::Vec3;
use signcast_synth::{Options, Rig, Synthesis, synthesize_with};

/// The rig of the built-in test skeleton (no hand tables, no nonmanuals).
pub fn tiny_rig() -> Rig {
    Rig::from_parts(
        signcast_synth::testing::tiny_skeleton(),
        &Default::default(),
    )
    .unwrap()
}

/// `sigml` synthesised on `rig` at the default options; every sign must succeed.
pub fn synthesize(rig: &Rig, sigml: &str) -> Synthesis {
    let parsed = signcast_sigml::parse(sigml.as_bytes());
    let out = synthesize_with(&parsed.document, rig, &Options::default());
    assert!(out.failures.is_empty(), "{:?}", out.failures);
    out
}

/// Wrist world positions (dominant, non-dominant) of every frame at 25 fps, on the test
/// skeleton.
pub fn wrists(sigml: &str) -> Vec<[Vec3; 2]> {
    let rig = tiny_rig();
    let out = synthesize(&rig, sigml);
    let w = [rig.sk.arms[0].wrist, rig.sk.arms[1].wrist];
    out.clip
        .frames(25.0)
        .map(|f| {
            let world = rig.sk.world(&f.pose.rotations);
            [world.pos[w[0]], world.pos[w[1]]]
        })
        .collect()
}

/// World positions of two sites in the last frame of `sigml` synthesised on `rig`.
pub fn last_frame_sites(rig: &Rig, sigml: &str, sites: [&str; 2]) -> (Vec3, Vec3) {
    let out = synthesize(rig, sigml);
    let last = out.clip.frames(25.0).last().unwrap();
    let world = rig.sk.world(&last.pose.rotations);
    let at = |name: &str| rig.sk.site_world(&world, name).unwrap();
    (at(sites[0]), at(sites[1]))
}
