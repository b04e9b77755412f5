//! A target motion that nests another target with a posture change (`boat`:
//! `tgt_motion{ tgt_motion{changeposture …}, handconstellation }`) ends in the inner
//! change's posture: orientation on the built-in test skeleton, handshape on avatar anna
//! (its hand tables; needs `SIGNCAST_REFERENCE`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;

use glam::Quat;
use signcast_avatar::Avatar;
use signcast_synth::{Options, Rig, synthesize_with};

fn tiny() -> Rig {
    Rig::from_parts(
        signcast_synth::testing::tiny_skeleton(),
        &Default::default(),
    )
    .unwrap()
}

fn anna() -> Option<Rig> {
    let avatars = PathBuf::from(std::env::var_os("SIGNCAST_REFERENCE")?).join("avatars");
    let avatar = Avatar::load(
        &avatars.join("anna"),
        Some(&avatars.join("COMMON").join("config.xml")),
    )
    .unwrap();
    Some(Rig::new(&avatar.asd, &avatar.config).unwrap())
}

/// The dominant hand's finger joint rotations (local) and wrist world rotation in the last
/// frame at 25 fps.
fn last_hand(rig: &Rig, manual: &str) -> (Vec<Quat>, Quat) {
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="t"><sign_manual>
        <handconfig handshape="flat" extfidir="o" palmor="d"/>
        <location_bodyarm location="chest"/>
        {manual}
        </sign_manual></hamgestural_sign></sigml>"#
    );
    let parsed = signcast_sigml::parse(sigml.as_bytes());
    let out = synthesize_with(&parsed.document, rig, &Options::default());
    assert!(out.failures.is_empty(), "{:?}", out.failures);
    let f = out.clip.frames(25.0).last().expect("a frame");
    let arm = &rig.sk.arms[0];
    let fingers = arm.fingers.iter().map(|&j| f.pose.rotations[j]).collect();
    let world = rig.sk.world(&f.pose.rotations);
    (fingers, world.rot[arm.wrist])
}

fn max_angle_deg(a: &[Quat], b: &[Quat]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| x.angle_between(*y).to_degrees())
        .fold(0.0, f32::max)
}

#[test]
fn nested_target_keeps_the_inner_handshape_change() {
    let Some(rig) = anna() else {
        println!("SIGNCAST_REFERENCE not set: skipping the nested handshape test");
        return;
    };
    let flat = last_hand(
        &rig,
        r#"<tgt_motion><directedmotion direction="d"/>
        <location_bodyarm location="stomach"/></tgt_motion>"#,
    );
    let direct = last_hand(
        &rig,
        r#"<tgt_motion><changeposture/><handconfig handshape="fist"/>
        <location_bodyarm location="stomach"/></tgt_motion>"#,
    );
    let nested = last_hand(
        &rig,
        r#"<tgt_motion>
          <tgt_motion><changeposture/><handconfig handshape="fist"/></tgt_motion>
          <location_bodyarm location="stomach"/>
        </tgt_motion>"#,
    );
    // The test is only meaningful if a fist differs from a flat hand here.
    assert!(
        max_angle_deg(&direct.0, &flat.0) > 30.0,
        "fist vs flat: {}°",
        max_angle_deg(&direct.0, &flat.0)
    );
    let d = max_angle_deg(&nested.0, &direct.0);
    assert!(d < 1.0, "nested fist differs from a direct one by {d}°");
}

#[test]
fn nested_target_keeps_the_inner_orientation_change() {
    let rig = tiny();
    let direct = last_hand(
        &rig,
        r#"<tgt_motion><changeposture/><handconfig extfidir="u" palmor="l"/>
        <location_bodyarm location="stomach"/></tgt_motion>"#,
    );
    let nested = last_hand(
        &rig,
        r#"<tgt_motion>
          <tgt_motion><changeposture/><handconfig extfidir="u" palmor="l"/></tgt_motion>
          <location_bodyarm location="stomach"/>
        </tgt_motion>"#,
    );
    let d = nested.1.angle_between(direct.1).to_degrees();
    assert!(
        d < 1.0,
        "nested orientation differs from a direct one by {d}°"
    );
}
