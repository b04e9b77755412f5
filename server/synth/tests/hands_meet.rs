//! Hand constellations reached by a target motion in a two-handed sign, on the built-in test
//! skeleton: a bare constellation (neither sites nor a location) brings the hands back
//! together, but not beside a parallel movement; both hands sent beside the body meet in its
//! middle.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::Vec3;

mod common;

/// Wrist world positions (dominant, non-dominant) of every frame at 25 fps.
fn wrists(manual: &str) -> Vec<[Vec3; 2]> {
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="t"><sign_manual both_hands="true" lr_symm="true">
        <handconfig handshape="fist"/><handconfig extfidir="uo"/><handconfig palmor="dl"/>
        {manual}
        </sign_manual></hamgestural_sign></sigml>"#
    );
    common::wrists(&sigml)
}

fn gap(f: &[Vec3; 2]) -> f32 {
    (f[0] - f[1]).length()
}

/// The hands' largest and final distance.
fn widest_and_last(frames: &[[Vec3; 2]]) -> (f32, f32) {
    let widest = frames.iter().map(gap).fold(0.0_f32, f32::max);
    (widest, gap(frames.last().unwrap()))
}

const APART: &str = r#"<location_bodyarm location="chest"/>
    <directedmotion direction="r" size="big"/>"#;

#[test]
fn bare_constellation_brings_the_hands_back_together() {
    let frames = wrists(&format!(
        r#"{APART}
        <tgt_motion><changeposture/><handconfig extfidir="o"/>
        <handconstellation contact="touch"/></tgt_motion>"#
    ));
    let start = gap(&frames[0]);
    let (widest, last) = widest_and_last(&frames);
    assert!(widest > 2.0 * last, "hands {widest} m apart, then {last} m");
    assert!(last < start, "hands end {last} m apart, began {start} m");
}

#[test]
fn bare_constellation_beside_a_parallel_movement_leaves_the_hands_apart() {
    let frames = wrists(&format!(
        r#"{APART}
        <par_motion>
        <tgt_motion><changeposture/><handconfig extfidir="o"/>
        <handconstellation contact="close"/></tgt_motion>
        <directedmotion direction="u"/>
        </par_motion>"#
    ));
    let (widest, last) = widest_and_last(&frames);
    assert!(last > 0.8 * widest, "hands {widest} m apart, then {last} m");
}

#[test]
fn both_hands_sent_beside_the_body_meet_in_its_middle() {
    let frames = wrists(
        r#"<handconstellation contact="touch"/>
        <tgt_motion><directedmotion direction="r" size="big"/>
        <location_bodyarm location="shoulders" side="right_beside"/></tgt_motion>"#,
    );
    let start = gap(&frames[0]);
    let last = frames.last().unwrap();
    let middle = 0.5 * (last[0].x + last[1].x);
    // Sideways the pair ends no further from the middle than it began, and together.
    assert!(
        middle.abs() < 0.25 * start,
        "pair ends at x = {middle} m (began {start} m apart)"
    );
    assert!(gap(last) < 0.5 * start, "hands end {} m apart", gap(last));
}
