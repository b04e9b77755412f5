//! Where a two-handed constellation with sites puts the non-dominant hand at its location, on
//! the built-in test skeleton: a pointing dominant hand on a flat other hand has that hand's
//! palm centre on the location; two flat hands keep the named site there. Without sites, a
//! pointing pair has its index tips at the location, and `shouldertop` with no side keeps its
//! height, in the middle. A horizontal circle from clock position "d" starts on the side
//! towards the other hand, as one without a start does.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::Vec3;

mod common;

/// The non-dominant palm centre and index tip in the last frame of a sign that only holds a
/// chest constellation with the given handshapes and sites (first site on the other hand).
fn nondominant_at_chest(dominant: &str, first: &str, second: &str) -> (Vec3, Vec3) {
    let rig = common::tiny_rig();
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="t"><sign_manual>
        <split_handconfig>
          <handconfig handshape="{dominant}"/>
          <handconfig handshape="flat"/>
        </split_handconfig>
        <split_handconfig>
          <handconfig extfidir="ol" palmor="d"/>
          <handconfig extfidir="or" palmor="u"/>
        </split_handconfig>
        <handconstellation contact="touch">
          {first}
          {second}
          <location_bodyarm location="chest" contact="close"/>
        </handconstellation>
        </sign_manual></hamgestural_sign></sigml>"#
    );
    common::last_frame_sites(&rig, &sigml, ["H-LP", "H-L2-TIP"])
}

const TIP: &str = r#"<location_hand location="tip" digits="2"/>"#;
const PALM: &str = r#"<location_hand location="palm"/>"#;

#[test]
fn pointing_hand_on_a_flat_hand_puts_its_palm_on_the_location() {
    // With the other palm as the named site, its palm is on the location under either reading.
    let (on_location, _) = nondominant_at_chest("finger2", PALM, PALM);
    let (palm, tip) = nondominant_at_chest("finger2", TIP, PALM);
    assert!(
        (palm - on_location).length() < 0.01,
        "palm {palm} is {} m off the location {on_location}",
        (palm - on_location).length()
    );
    assert!(
        (tip - on_location).length() > 0.03,
        "tip {tip} on the location"
    );
}

#[test]
fn flat_hands_keep_the_named_site_on_the_location() {
    let (on_location, _) = nondominant_at_chest("flat", PALM, PALM);
    let (_, tip) = nondominant_at_chest("flat", TIP, PALM);
    assert!(
        (tip - on_location).length() < 0.01,
        "tip {tip} is {} m off the location {on_location}",
        (tip - on_location).length()
    );
}

/// The dominant palm centre and index tip in the last frame of a sign that only holds a
/// constellation without sites at `location`.
fn pair_at(handshape: &str, location: &str) -> (Vec3, Vec3) {
    let rig = common::tiny_rig();
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="t"><sign_manual both_hands="true" lr_symm="true">
        <handconfig handshape="{handshape}"/><handconfig extfidir="o"/><handconfig palmor="d"/>
        <handconstellation contact="touch">
          <location_bodyarm location="{location}"/>
        </handconstellation>
        </sign_manual></hamgestural_sign></sigml>"#
    );
    common::last_frame_sites(&rig, &sigml, ["H-RP", "H-R2-TIP"])
}

#[test]
fn pointing_pair_has_its_index_tips_where_flat_hands_have_their_palms() {
    let (flat_palm, _) = pair_at("flat", "shoulders");
    let (palm, tip) = pair_at("finger2", "shoulders");
    assert!(
        (tip.z - flat_palm.z).abs() < 0.01,
        "index tip at depth {}, flat palm at {}",
        tip.z,
        flat_palm.z
    );
    assert!(palm.z < flat_palm.z - 0.02, "palm at depth {}", palm.z);
}

#[test]
fn shouldertop_pair_keeps_its_height_in_the_middle() {
    let (_, low) = pair_at("finger2", "shoulders");
    let (_, top) = pair_at("finger2", "shouldertop");
    assert!(top.y > low.y + 0.02, "tips at {} and {} m", top.y, low.y);
    assert!(
        (top.x - low.x).abs() < 0.01,
        "tips at x {} and {}",
        top.x,
        low.x
    );
    assert!(
        (top.z - low.z).abs() < 0.01,
        "tips at z {} and {}",
        top.z,
        low.z
    );
}

/// Both wrists in every frame of a two-handed horizontal circle with the given start.
fn circle(start: &str) -> Vec<[Vec3; 2]> {
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="t"><sign_manual both_hands="true" lr_symm="true">
        <handconfig handshape="finger2"/><handconfig extfidir="o"/><handconfig palmor="d"/>
        <location_bodyarm location="chest"/>
        <circularmotion axis="u" {start}/>
        </sign_manual></hamgestural_sign></sigml>"#
    );
    common::wrists(&sigml)
}

#[test]
fn horizontal_circle_from_d_starts_towards_the_other_hand() {
    let from_d = circle(r#"start="d""#);
    let plain = circle("");
    assert_eq!(from_d.len(), plain.len());
    let apart = from_d
        .iter()
        .zip(&plain)
        .flat_map(|(a, b)| [(a[0] - b[0]).length(), (a[1] - b[1]).length()])
        .fold(0.0_f32, f32::max);
    assert!(apart < 0.002, "the circles are up to {apart} m apart");
}
