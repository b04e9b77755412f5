//! The non-dominant hand: passive in a sign without `both_hands`, backwards in an
//! out-of-phase sign (sigml.md §3.1), on the built-in test skeleton.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::wrists;

#[test]
fn passive_hand_holds_while_the_dominant_hand_moves() {
    let frames = wrists(
        r#"<sigml><hamgestural_sign gloss="t"><sign_manual>
        <split_handconfig><handconfig handshape="flat"/><handconfig handshape="fist"/></split_handconfig>
        <handconfig extfidir="o" palmor="d"/>
        <handconstellation contact="touch"><location_hand location="tip" digits="2"/><location_hand location="palm"/></handconstellation>
        <directedmotion direction="u" size="big"/>
        </sign_manual></hamgestural_sign></sigml>"#,
    );
    // The last third of the clip is the motion (the first part is the transition).
    let n = frames.len();
    let tail = &frames[n * 2 / 3..];
    let d_moved = (tail[tail.len() - 1][0] - tail[0][0]).length();
    let nd_moved = tail
        .iter()
        .map(|f| (f[1] - tail[0][1]).length())
        .fold(0.0_f32, f32::max);
    assert!(d_moved > 0.02, "dominant hand moved {d_moved} m");
    assert!(nd_moved < 1e-3, "passive hand moved {nd_moved} m");
}

#[test]
fn out_of_phase_waves_go_backwards_and_straight_moves_stay_in_phase() {
    let sign = |flags: &str, motion: &str| {
        format!(
            r#"<sigml><hamgestural_sign gloss="t"><sign_manual both_hands="true" lr_symm="true" {flags}>
            <handconfig handshape="fist" extfidir="o" palmor="d"/>
            <location_bodyarm location="chest"/>
            <directedmotion direction="u" size="big" {motion}/>
            </sign_manual></hamgestural_sign></sigml>"#
        )
    };
    let wavy = r#"zigzag_style="wavy""#;
    let out = r#"outofphase="true""#;
    for (flags, motion, opposite) in [("", wavy, false), (out, wavy, true), (out, "", false)] {
        let frames = wrists(&sign(flags, motion));
        let n = frames.len();
        // Vertical travel of each hand over the middle of the motion.
        let (a, b) = (frames[n * 3 / 4 - 2], frames[n * 3 / 4 + 2]);
        let dy = [b[0].y - a[0].y, b[1].y - a[1].y];
        assert!(
            dy[0] > 0.0,
            "{flags} {motion}: dominant hand not moving up: {dy:?}"
        );
        assert_eq!(dy[1] < 0.0, opposite, "{flags} {motion}: other hand {dy:?}");
    }
}
