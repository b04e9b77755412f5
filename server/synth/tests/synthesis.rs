//! Behaviour of synthesis on a small avatar built in code (no JASigning files): arm IK reach,
//! timing arithmetic, the shapes of motions.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::{Quat, Vec3};
use signcast_sigml::document::{
    CircularMotion, DirectedMotion, Direction, Document, HandConfig, HandConfigItem, Handshape,
    Manual, Motion, MotionKind, Repetition, RepetitionAttrs, Sign, Size,
};
use signcast_synth::skeleton::Hand;
use signcast_synth::testing::tiny_skeleton;
use signcast_synth::{Options, Rig, Settings, ik, synthesize_with};

fn rig() -> Rig {
    Rig::from_parts(tiny_skeleton(), &Settings::default()).unwrap()
}

fn sign(motions: Vec<Motion>) -> Document {
    let cfg = HandConfig {
        handshape: Some(Handshape::Flat),
        extfidir: Some(Direction::Out),
        palmor: Some(signcast_sigml::document::Direction8::Down),
        ..HandConfig::default()
    };
    Document {
        signs: vec![Sign {
            gloss: "TEST".into(),
            manual: Some(Manual {
                hand_configs: vec![HandConfigItem::Both(cfg)],
                motions,
                ..Manual::default()
            }),
            ..Sign::default()
        }],
    }
}

fn directed(d: Direction) -> Motion {
    Motion::new(MotionKind::Directed(DirectedMotion::new(d)))
}

/// The synthesis of a SiGML document that must parse cleanly and synthesize every sign.
fn synthesize_checked(rig: &Rig, sigml: &[u8]) -> signcast_synth::Synthesis {
    let parsed = signcast_sigml::parse(sigml);
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    let s = synthesize_with(&parsed.document, rig, &Options { fps: 25.0 });
    assert!(s.failures.is_empty(), "{:?}", s.failures);
    s
}

/// World position of the dominant wrist at time t.
fn wrist_at(rig: &Rig, clip: &signcast_clip::Clip, t: f32) -> Vec3 {
    let pose = clip.sample(t);
    let w = rig.sk.world(&pose.rotations);
    w.pos[rig.sk.arms[0].wrist]
}

/// The dominant wrist every 10 ms through the clip's first sign, from its start.
fn wrist_path(rig: &Rig, clip: &signcast_clip::Clip) -> Vec<Vec3> {
    let span = &clip.signs[0];
    let mut path = Vec::new();
    let mut t = span.start;
    while t < span.end {
        path.push(wrist_at(rig, clip, t));
        t += 0.01;
    }
    path
}

#[test]
fn ik_reaches_targets_inside_the_arm_and_sets_the_hand_rotation() {
    let rig = rig();
    let sk = &rig.sk;
    let shoulder = rig.rest.pos[sk.arms[0].upper];
    let hand_rot = Quat::from_rotation_y(0.7) * Quat::from_rotation_x(-0.4);
    for target in [
        shoulder + Vec3::new(0.1, -0.3, 0.3),
        shoulder + Vec3::new(-0.1, 0.1, 0.35),
        shoulder + Vec3::new(0.2, -0.1, 0.2),
    ] {
        let pose = ik::solve(sk, &rig.rest, &rig.reach, Hand::Dominant, target, hand_rot);
        let mut local = sk.bind.clone();
        let arm = &sk.arms[0];
        pose.set(arm, &mut local);
        let w = sk.world(&local);
        assert!(
            (w.pos[arm.wrist] - target).length() < 1e-3,
            "missed {target}: {}",
            w.pos[arm.wrist]
        );
        assert!(w.rot[arm.wrist].angle_between(hand_rot) < 1e-3);
        // A natural elbow hangs below the shoulder-wrist line.
        let mid = (shoulder + target) * 0.5;
        assert!(
            w.pos[arm.lower].y < mid.y + 1e-3,
            "elbow raised for {target}"
        );
    }
}

/// A target far out of reach: the clavicle turns the shoulder towards it as far as it may, and
/// the arm reaches out from there, almost straight, along the target's direction.
#[test]
fn ik_clamps_unreachable_targets_along_their_direction() {
    let rig = rig();
    let sk = &rig.sk;
    let arm = &sk.arms[0];
    let rest_shoulder = rig.rest.pos[arm.upper];
    let dir = Vec3::new(-0.3, -0.2, 0.9).normalize();
    let pose = ik::solve(
        sk,
        &rig.rest,
        &rig.reach,
        Hand::Dominant,
        rest_shoulder + dir * 5.0,
        Quat::IDENTITY,
    );
    let wrist = ik::wrist_position(sk, &rig.rest, arm, &pose);
    let mut local = sk.bind.clone();
    pose.set(arm, &mut local);
    let shoulder = sk.world(&local).pos[arm.upper];
    assert!(
        (shoulder - rest_shoulder).dot(dir) > 0.01,
        "the shoulder stays: {shoulder}"
    );
    let reach = arm.upper_len + arm.fore_len;
    let d = wrist - shoulder;
    assert!(
        d.length() < reach && d.length() > 0.95 * reach,
        "{}",
        d.length()
    );
    assert!(d.normalize().dot(dir) > 0.999, "{}", d.normalize().dot(dir));
}

#[test]
fn timing_follows_std_move_and_manner() {
    let rig = rig();
    let t = rig.timing;
    let opts = Options::default();
    let one = synthesize_with(&sign(vec![directed(Direction::Up)]), &rig, &opts);
    let expect = t.transition() + t.move_time();
    assert!(
        (one.clip.duration - expect).abs() < 1e-4,
        "{} vs {expect}",
        one.clip.duration
    );

    let mut fast = directed(Direction::Up);
    fast.attrs.fast = true;
    let f = synthesize_with(&sign(vec![fast]), &rig, &opts);
    assert!((f.clip.duration - (t.transition() + t.fast * t.move_time())).abs() < 1e-4);

    let rep = Motion::new(MotionKind::Repeat {
        motion: Box::new(directed(Direction::Up)),
        repetition: RepetitionAttrs {
            repetition: Some(Repetition::Fromstart),
            ..RepetitionAttrs::default()
        },
    });
    let r = synthesize_with(&sign(vec![rep]), &rig, &opts);
    let d = t.move_time();
    assert!((r.clip.duration - (t.transition() + 2.0 * d + t.lax_return * d)).abs() < 1e-4);

    // Two signs run back to back; the second starts where the first ended.
    let mut two = sign(vec![directed(Direction::Up)]);
    two.signs.push(two.signs[0].clone());
    let s = synthesize_with(&two, &rig, &opts);
    assert_eq!(s.clip.signs.len(), 2);
    assert!((s.clip.signs[1].start - s.clip.signs[0].end).abs() < 1e-6);
    assert!((s.clip.duration - 2.0 * expect).abs() < 1e-4);
    assert_eq!(s.clip.signs[0].gloss, "test");
}

#[test]
fn a_straight_move_goes_its_size_in_its_direction() {
    let rig = rig();
    let opts = Options::default();
    let mut small = DirectedMotion::new(Direction::Left);
    small.size = Some(Size::Small);
    for (m, len) in [
        (directed(Direction::Left), rig.space.move_size),
        (
            Motion::new(MotionKind::Directed(small)),
            rig.space.move_size * 0.4,
        ),
    ] {
        let s = synthesize_with(&sign(vec![m]), &rig, &opts);
        let start = wrist_at(&rig, &s.clip, rig.timing.transition());
        let end = wrist_at(&rig, &s.clip, s.clip.duration);
        let d = end - start;
        assert!(
            (d.length() - len).abs() < 0.01,
            "moved {} not {len}",
            d.length()
        );
        assert!(d.normalize().dot(Vec3::X) > 0.99, "direction {d}");
    }
}

#[test]
fn a_circle_comes_back_to_its_start_and_keeps_its_radius() {
    let rig = rig();
    let s = synthesize_with(
        &sign(vec![Motion::new(MotionKind::Circular(
            CircularMotion::new(Direction::Out),
        ))]),
        &rig,
        &Options::default(),
    );
    let t0 = rig.timing.transition();
    let start = wrist_at(&rig, &s.clip, t0);
    let end = wrist_at(&rig, &s.clip, s.clip.duration);
    assert!((end - start).length() < 0.005);
    let samples: Vec<Vec3> = (0..=40)
        .map(|i| wrist_at(&rig, &s.clip, t0 + (s.clip.duration - t0) * i as f32 / 40.0))
        .collect();
    let centre = samples.iter().copied().sum::<Vec3>() / samples.len() as f32;
    let radius = 1.05 * rig.space.move_size * 0.5;
    for p in &samples {
        assert!(
            ((*p - centre).length() - radius).abs() < 0.02,
            "off the circle: {p}"
        );
        // In the plane facing the signer (axis out = Z).
        assert!((p.z - centre.z).abs() < 0.01);
    }
}

#[test]
fn no_wrist_jumps_between_frames() {
    let rig = rig();
    let ms = vec![
        directed(Direction::Up),
        Motion::new(MotionKind::Circular(CircularMotion::new(Direction::Left))),
        directed(Direction::DownRight),
    ];
    let s = synthesize_with(&sign(ms), &rig, &Options::default());
    let mut last: Option<Vec3> = None;
    for f in s.clip.frames(25.0) {
        let w = rig.sk.world(&f.pose.rotations).pos[rig.sk.arms[0].wrist];
        if let Some(l) = last {
            assert!(
                (w - l).length() < 0.15,
                "step {} at frame {}",
                (w - l).length(),
                f.index
            );
        }
        last = Some(w);
    }
}

/// A body location on the arm is on the other arm (the dominant hand cannot reach its own):
/// with the non-dominant hand in front of the chest, the dominant palm goes to the site on
/// that lower arm, not to a place beside the body at chest height.
#[test]
fn an_arm_site_of_the_dominant_hand_is_on_the_other_arm() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="ON_ARM"><sign_manual>
        <split_handconfig>
          <handconfig handshape="flat"/>
          <handconfig handshape="flat"/>
        </split_handconfig>
        <split_handconfig>
          <handconfig extfidir="o" palmor="l"/>
          <handconfig extfidir="or" palmor="d"/>
        </split_handconfig>
        <split_location>
          <location_bodyarm location="lowerarm" side="right_beside" contact="touch"/>
          <location_bodyarm location="chest"/>
        </split_location>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let span = &s.clip.signs[0];
    // The held posture, after the transition into it.
    let pose = s.clip.sample(span.end - 0.02);
    let w = rig.sk.world(&pose.rotations);
    let palm = rig.sk.site_world(&w, "H-RP").unwrap();
    let arm_site = rig.sk.site_world(&w, "A-LLO").unwrap();
    assert!(
        (palm - arm_site).length() < 0.03,
        "palm {palm} is {:.3} m from the other lower arm's site {arm_site}",
        (palm - arm_site).length()
    );
}

/// A one-sign document of `manual`'s content, its clip, and the dominant wrist where the sign
/// ends and the first time it comes within 5 mm of there.
fn end_and_arrival(rig: &Rig, manual: &str) -> (Vec3, f32) {
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="T"><sign_manual {manual}</sign_manual></hamgestural_sign></sigml>"#
    );
    let s = synthesize_checked(rig, sigml.as_bytes());
    let span = &s.clip.signs[0];
    let end = wrist_at(rig, &s.clip, span.end);
    let mut t = span.start;
    while t < span.end && (wrist_at(rig, &s.clip, t) - end).length() > 0.005 {
        t += 0.01;
    }
    (end, t - span.start)
}

#[test]
fn a_straight_movement_beside_a_target_at_a_body_location_adds_nothing_and_sets_the_pace() {
    let rig = rig();
    let start = r#">
        <handconfig handshape="finger2" extfidir="uo" palmor="dl"/>
        <location_bodyarm location="head" contact="close"/>"#;
    let target = r#"<tgt_motion><changeposture/><handconfig extfidir="o" palmor="d"/>
        <location_bodyarm location="chest" side="right_at"/></tgt_motion>"#;
    let alone = end_and_arrival(&rig, &format!("{start}{target}"));
    let beside = end_and_arrival(
        &rig,
        &format!(
            r#"{start}<par_motion>{target}<directedmotion direction="d" slow="true"/></par_motion>"#
        ),
    );
    // Where the hand ends: the target's place, not that place moved down once more.
    assert!(
        (beside.0 - alone.0).length() < 0.005,
        "beside a movement the wrist ends at {}, alone at {}",
        beside.0,
        alone.0
    );
    // The slow movement is longer than the posture change: the hand takes that long to get
    // there instead of arriving early and waiting.
    assert!(
        beside.1 > alone.1 + 0.1,
        "arrives after {:.2} s beside a slow movement, {:.2} s alone",
        beside.1,
        alone.1
    );
}

#[test]
fn beside_a_circle_a_target_at_a_body_location_takes_the_whole_group_to_get_there() {
    let rig = rig();
    let start = r#">
        <handconfig handshape="finger2" extfidir="u" palmor="u"/>
        <location_bodyarm location="underchin"/>"#;
    let target = r#"<tgt_motion><changeposture/><handconfig handshape="finger2345"/>
        <handconfig extfidir="o" palmor="d"/><location_bodyarm location="chest"/></tgt_motion>"#;
    // The time the wrist first comes within 5 mm of the height where the sign ends (a circle
    // about the vertical axis moves it in no other way).
    let lowered = |manual: &str| {
        let sigml = format!(
            r#"<sigml><hamgestural_sign gloss="T"><sign_manual {manual}</sign_manual></hamgestural_sign></sigml>"#
        );
        let s = synthesize_checked(&rig, sigml.as_bytes());
        let span = &s.clip.signs[0];
        let end = wrist_at(&rig, &s.clip, span.end).y;
        let mut t = span.start;
        while t < span.end && (wrist_at(&rig, &s.clip, t).y - end).abs() > 0.005 {
            t += 0.01;
        }
        (t - span.start, span.end - span.start)
    };
    let (alone, _) = lowered(&format!("{start}{target}"));
    let (beside, length) = lowered(&format!(
        r#"{start}<par_motion>{target}<circularmotion axis="u"/></par_motion>"#
    ));
    // The circle is longer than the posture change: the hand comes down to the chest as the
    // circle ends, not before it and circling there.
    assert!(
        beside > alone + 0.1 && beside > length - 0.15,
        "down after {beside:.2} s of {length:.2} s beside a circle, {alone:.2} s alone"
    );
}

#[test]
fn an_arm_site_as_the_location_of_both_hands_is_left_out() {
    let rig = rig();
    let sign = |location: &str| {
        end_and_arrival(
            &rig,
            &format!(
                r#"both_hands="true" lr_symm="true">
                <handconfig handshape="cee12open" extfidir="ol" palmor="d"/>
                <location_bodyarm location="shoulders" contact="armextended"/>
                <tgt_motion><changeposture/><handconfig handshape="finger2345" extfidir="d"/>
                {location}</tgt_motion>"#
            ),
        )
        .0
    };
    let at_elbow = sign(r#"<location_bodyarm location="elbowinside"/>"#);
    let posture_only = sign("");
    assert!(
        (at_elbow - posture_only).length() < 0.001,
        "with the elbow as location the wrist ends at {at_elbow}, without at {posture_only}"
    );
}

#[test]
fn both_hands_between_a_central_site_and_one_beside_the_body_are_each_on_their_side() {
    let rig = rig();
    let hand = r#"<handconfig handshape="flat" extfidir="u" palmor="u"/>"#;
    let apart = |location: &str| palms_apart(&rig, hand, location);
    let central = apart(r#"<location_bodyarm location="shouldertop" second_location="head"/>"#);
    let beside = apart(
        r#"<location_bodyarm location="shouldertop" second_location="head" second_side="right_beside"/>"#,
    );
    assert!(
        beside > central + 0.05,
        "wrists {beside:.3} m apart towards beside the head, {central:.3} m at the middle"
    );
}

#[test]
fn a_passive_hand_in_front_of_the_chest_is_placed_by_its_handshapes_own_point() {
    let rig = rig();
    // The passive hand's index tip (a pointing shape) and palm centre (a flat hand) where the
    // dominant hand has reached the chest.
    let manual = |shape: &str| {
        format!(
            r#"><split_handconfig><handconfig handshape="finger2"/><handconfig handshape="{shape}"/>
            </split_handconfig>
            <split_handconfig><handconfig extfidir="l" palmor="l"/>
            <handconfig extfidir="r" palmor="r"/></split_handconfig>
            <location_bodyarm location="chest" contact="close"/>"#
        )
    };
    assert_placed_by_own_point(&rig, manual, 'L');
}

#[test]
fn a_first_constellation_touching_where_it_stands_makes_a_later_body_location_a_touch() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T"><sign_manual>
        <handconfig handshape="finger2" extfidir="u" palmor="l"/>
        <handconstellation contact="touch">
          <location_hand location="tip" digits="2"/>
          <location_hand location="tip" digits="2"/>
        </handconstellation>
        <tgt_motion><changeposture/><handconfig extfidir="l" palmor="d"/>
          <location_bodyarm location="chest"/></tgt_motion>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let pose = s.clip.sample(s.clip.signs[0].end);
    let w = rig.sk.world(&pose.rotations);
    let tip = rig.sk.site_world(&w, "H-R2-TIP").unwrap();
    let chest = rig.sk.site_world(&w, "T-CC").unwrap();
    // The constellation's own site, the index tip, ends on the chest, not in front of it.
    assert!(
        (tip - chest).length() < 0.02,
        "index tip {tip} is {:.3} m from the chest's site {chest}",
        (tip - chest).length()
    );
}

/// Where a site of the avatar is at the end of a one-sign document of `manual`'s content (its
/// attributes, `>`, its elements, as for [`end_and_arrival`]).
fn site_at_end(rig: &Rig, manual: &str, site: &str) -> Vec3 {
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="T"><sign_manual {manual}</sign_manual></hamgestural_sign></sigml>"#
    );
    let s = synthesize_checked(rig, sigml.as_bytes());
    let pose = s.clip.sample(s.clip.signs[0].end);
    let w = rig.sk.world(&pose.rotations);
    rig.sk.site_world(&w, site).unwrap()
}

/// Where a one-handed sign puts the index tip of a hand pointing up, palm left, at the body
/// location with `attrs`.
fn pointing_tip_at(rig: &Rig, attrs: &str) -> Vec3 {
    let manual = format!(
        r#"><handconfig handshape="finger2" extfidir="u" palmor="l"/>
        <location_bodyarm {attrs}/>"#
    );
    site_at_end(rig, &manual, "H-R2-TIP")
}

/// How far apart the palm centres are once both hands of a left/right symmetric sign with
/// `handconfig` have reached `location`.
fn palms_apart(rig: &Rig, handconfig: &str, location: &str) -> f32 {
    let manual = format!(r#"both_hands="true" lr_symm="true">{handconfig}{location}"#);
    (site_at_end(rig, &manual, "H-RP") - site_at_end(rig, &manual, "H-LP")).length()
}

#[test]
fn a_lone_hand_without_a_location_is_placed_by_its_handshapes_own_point() {
    let rig = rig();
    // The dominant hand's index tip (a pointing shape) and palm centre (a flat hand) once it
    // has reached the sign's start in neutral space.
    let manual =
        |shape: &str| format!(r#"><handconfig handshape="{shape}" extfidir="o" palmor="d"/>"#);
    assert_placed_by_own_point(&rig, manual, 'R');
}

/// The hand on `side` (R or L) of `manual(shape)` ends with a pointing hand's index tip where
/// a flat hand's palm centre is: each handshape is placed by its own point.
fn assert_placed_by_own_point(rig: &Rig, manual: impl Fn(&str) -> String, side: char) {
    let tip = site_at_end(rig, &manual("finger2"), &format!("H-{side}2-TIP"));
    let palm = site_at_end(rig, &manual("flat"), &format!("H-{side}P"));
    assert!(
        (tip - palm).length() < 0.01,
        "the pointing hand's index tip is at {tip}, the flat hand's palm at {palm}"
    );
}

#[test]
fn both_hands_close_to_the_middle_of_the_face_stand_either_side_of_it() {
    let rig = rig();
    let hand = r#"<handconfig handshape="finger2345" extfidir="o" palmor="d"/>"#;
    let apart = |site: &str| {
        palms_apart(
            &rig,
            hand,
            &format!(r#"<location_bodyarm location="{site}" contact="close"/>"#),
        )
    };
    let chin = apart("chin");
    let chest = apart("chest");
    assert!(
        (chin - chest).abs() < 0.01,
        "the palms are {chin:.3} m apart at the chin, {chest:.3} m at the chest"
    );
}

#[test]
fn a_passive_hand_in_a_bare_constellation_without_a_location_stands_in_the_middle() {
    let rig = rig();
    let manual = r#"><split_handconfig><handconfig handshape="fist"/>
        <handconfig handshape="flat"/></split_handconfig>
        <handconfig extfidir="o" palmor="d"/>
        <handconstellation contact="close"/>"#;
    let palm = site_at_end(&rig, manual, "H-LP");
    let other = site_at_end(&rig, manual, "H-RP");
    // The tiny avatar's middle is x = 0; the dominant hand is beside the passive one, on its
    // own side.
    assert!(palm.x.abs() < 0.005, "the passive palm is at {palm}");
    assert!(other.x < -0.05, "the dominant palm is at {other}");
}

#[test]
fn both_hands_at_each_others_sites_are_centred_on_the_neutral_place() {
    let rig = rig();
    // The two palms once the hands have reached the sign's location.
    let palms = |attrs: &str| {
        let sigml = format!(
            r#"<sigml><hamgestural_sign gloss="T"><sign_manual {attrs}>
            <split_handconfig>
              <handconfig handshape="flat" extfidir="o" palmor="l"/>
              <handconfig handshape="flat" extfidir="o" palmor="r"/>
            </split_handconfig>
            <split_location>
              <location_hand location="palm"/>
              <location_hand location="palm"/>
            </split_location>
            </sign_manual></hamgestural_sign></sigml>"#
        );
        let s = synthesize_checked(&rig, sigml.as_bytes());
        let pose = s.clip.sample(s.clip.signs[0].end);
        let w = rig.sk.world(&pose.rotations);
        (
            rig.sk.site_world(&w, "H-RP").unwrap(),
            rig.sk.site_world(&w, "H-LP").unwrap(),
        )
    };
    // A passive other hand has its palm on the neutral place.
    let (_, neutral) = palms("");
    let (right, left) = palms(r#"both_hands="true""#);
    let mid = (right + left) * 0.5;
    assert!(
        (mid - neutral).length() < 0.01 && (right - left).length() > 0.1,
        "palms at {right} and {left}: their middle is {:.3} m from the neutral place {neutral}",
        (mid - neutral).length()
    );
}

#[test]
fn hands_meeting_at_their_sites_are_moved_by_the_targets_own_movement() {
    let rig = rig();
    // Where the other hand's wrist ends when the hands come together at their palms with
    // `inner` as the target's own motion.
    let nd_end = |symm: &str, inner: &str| {
        let sigml = format!(
            r#"<sigml><hamgestural_sign gloss="T"><sign_manual both_hands="true" {symm}>
            <handconfig handshape="flat" extfidir="o" palmor="l"/>
            <location_bodyarm location="chest"/>
            <tgt_motion>{inner}<handconstellation contact="close">
              <location_hand location="palm"/><location_hand location="palm"/>
            </handconstellation></tgt_motion>
            </sign_manual></hamgestural_sign></sigml>"#
        );
        let s = synthesize_checked(&rig, sigml.as_bytes());
        let pose = s.clip.sample(s.clip.signs[0].end);
        rig.sk.world(&pose.rotations).pos[rig.sk.arms[1].wrist]
    };
    let lr = r#"lr_symm="true""#;
    let down = nd_end(lr, r#"<directedmotion direction="d"/>"#);
    let still = nd_end(lr, r#"<nomotion/>"#);
    // One straight move of the tiny arm is 17 cm.
    assert!(
        still.y - down.y > 0.12,
        "the hands meet with the other wrist at {down} moving down, at {still} without moving"
    );
    // One hand moving out and the other in leave the pair where it was.
    let oi = r#"lr_symm="true" oi_symm="true""#;
    let out_in = nd_end(oi, r#"<directedmotion direction="o"/>"#);
    let still = nd_end(oi, r#"<nomotion/>"#);
    assert!(
        (out_in.z - still.z).abs() < 0.01,
        "the other wrist ends at {out_in} moving in, at {still} without moving"
    );
}

#[test]
fn a_hand_close_to_the_other_palm_is_a_hands_distance_off_it_the_way_it_faces() {
    let rig = rig();
    let manual = r#"><split_handconfig><handconfig handshape="flat" extfidir="o" palmor="d"/>
        <handconfig handshape="flat" extfidir="o" palmor="u"/></split_handconfig>
        <handconstellation contact="close"><location_hand location="palm"/>
        <location_hand location="palm"/></handconstellation>"#;
    let off = site_at_end(&rig, manual, "H-RP") - site_at_end(&rig, manual, "H-LP");
    // The other palm faces up: the dominant palm is 10 cm above it, not beside it.
    assert!(
        (off - Vec3::new(0.0, 0.1, 0.0)).length() < 0.01,
        "the dominant palm is {off} off the other palm"
    );
    // Close to an edge of the other hand is further off (15.5 cm).
    let manual = r#"><split_handconfig><handconfig handshape="flat" extfidir="o" palmor="d"/>
        <handconfig handshape="flat" extfidir="o" palmor="d"/></split_handconfig>
        <handconstellation contact="close"><location_hand location="thumbside"/>
        <location_hand location="pinkyside"/></handconstellation>"#;
    let edges = (site_at_end(&rig, manual, "H-RU") - site_at_end(&rig, manual, "H-LR")).length();
    assert!(
        (edges - 0.155).abs() < 0.01,
        "the edges are {edges:.3} m apart"
    );
}

#[test]
fn a_zigzag_moving_sideways_swings_level_in_first() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T"><sign_manual>
        <handconfig handshape="flat" extfidir="o" palmor="d"/>
        <location_bodyarm location="chest"/>
        <directedmotion direction="r" zigzag_style="wavy"/>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let span = &s.clip.signs[0];
    let end = wrist_at(&rig, &s.clip, span.end);
    // The movement itself: back from the end while the wrist was further left (the way into
    // the location came from the right).
    let mut moving = vec![end];
    let mut t = span.end - 0.01;
    while t > span.start {
        let p = wrist_at(&rig, &s.clip, t);
        if p.x < moving[moving.len() - 1].x - 1e-4 {
            break;
        }
        moving.push(p);
        t -= 0.01;
    }
    moving.reverse();
    let (lo_y, hi_y) = moving
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.y), b.max(p.y)));
    let deepest = moving.iter().map(|p| p.z).fold(f32::MAX, f32::min);
    let first = moving.iter().find(|p| (p.z - end.z).abs() > 0.01).unwrap();
    assert!(
        (end.x - moving[0].x).abs() > 0.15
            && hi_y - lo_y < 0.01
            && end.z - deepest > 0.02
            && first.z < end.z,
        "moving right {:.3} m the wrist rises and falls {:.3} m, swings {:.3} m in, first to \
         {first}",
        (end.x - moving[0].x).abs(),
        hi_y - lo_y,
        end.z - deepest
    );
}

#[test]
fn a_vertical_zigzag_of_both_hands_swings_mirrored() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T">
      <sign_manual both_hands="true" lr_symm="true">
        <handconfig handshape="flat" extfidir="o" palmor="l"/>
        <location_bodyarm location="chest"/>
        <directedmotion direction="d" zigzag_style="wavy"/>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let span = &s.clip.signs[0];
    let wrists = |t: f32| {
        let w = rig.sk.world(&s.clip.sample(t).rotations);
        (w.pos[rig.sk.arms[0].wrist], w.pos[rig.sk.arms[1].wrist])
    };
    // Each hand's sideways swing away from where it ends; its largest while moving down.
    let (end_d, end_n) = wrists(span.end);
    let mut t = span.end;
    let mut swing = (0.0_f32, 0.0_f32);
    while t > span.start && wrists(t).0.y < end_d.y + 0.15 {
        let (d, n) = wrists(t);
        if (d.x - end_d.x).abs() > swing.0.abs() {
            swing = (d.x - end_d.x, n.x - end_n.x);
        }
        t -= 0.01;
    }
    assert!(
        swing.0.abs() > 0.01 && (swing.0 + swing.1).abs() < 0.002,
        "the dominant wrist swings {:.3} m sideways, the other {:.3} m",
        swing.0,
        swing.1
    );
}

#[test]
fn a_zigzag_swings_half_as_wide_as_its_length() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T"><sign_manual>
        <handconfig handshape="flat" extfidir="o" palmor="l"/>
        <location_bodyarm location="chest"/>
        <directedmotion direction="d" zigzag_style="wavy"/>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let span = &s.clip.signs[0];
    // The movement down: back from the end while the wrist was higher (the way into the
    // location came up from below).
    let mut moving = vec![wrist_at(&rig, &s.clip, span.end)];
    let mut t = span.end - 0.01;
    while t > span.start {
        let p = wrist_at(&rig, &s.clip, t);
        if p.y < moving[moving.len() - 1].y - 1e-4 {
            break;
        }
        moving.push(p);
        t -= 0.01;
    }
    let extent = |f: fn(&Vec3) -> f32| {
        let v: Vec<f32> = moving.iter().map(f).collect();
        v.iter().copied().fold(f32::MIN, f32::max) - v.iter().copied().fold(f32::MAX, f32::min)
    };
    let (len, swing) = (extent(|p| p.y), extent(|p| p.x));
    // 1.5 × `zigzag_ratio` (a third) of half the length each way.
    assert!(
        (swing / len - 0.495).abs() < 0.03,
        "moving {len:.3} m down the wrist swings {swing:.3} m sideways"
    );
}

#[test]
fn after_backwards_motions_a_motion_in_phase_begins_where_the_hand_would_be_in_phase() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T">
      <sign_manual both_hands="true" lr_symm="true" outofphase="true">
        <handconfig handshape="flat" extfidir="o" palmor="l"/>
        <location_bodyarm location="chest"/>
        <directedmotion direction="d" zigzag_style="wavy"/>
        <tgt_motion><changeposture/><handconfig handshape="fist"/></tgt_motion>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let w = rig.sk.world(&s.clip.sample(s.clip.signs[0].end).rotations);
    let (d, n) = (w.pos[rig.sk.arms[0].wrist], w.pos[rig.sk.arms[1].wrist]);
    // Both hands end the posture change one move below the chest, not the other hand back up
    // where its backwards movement ended.
    assert!(
        (d.y - n.y).abs() < 0.01,
        "the dominant wrist ends at {d}, the other at {n}"
    );
}

#[test]
fn a_hand_close_beside_the_face_is_out_to_that_side_not_in_front() {
    let rig = rig();
    let tip = |contact: &str| {
        pointing_tip_at(
            &rig,
            &format!(r#"location="nose" side="right_beside"{contact}"#),
        )
    };
    let (beside, close) = (tip(""), tip(r#" contact="close""#));
    // Close beside: a hand's distance out to the side and a little in front of the nose, i.e.
    // further out than plain beside and not a whole hand's distance in front of it.
    let d = close - beside;
    assert!(
        d.x < -0.02 && d.z < 0.05,
        "close beside the nose the index tip is at {close}, beside it at {beside}"
    );
}

#[test]
fn beside_a_face_site_off_the_middle_is_as_far_again_out() {
    let rig = rig();
    let tip = |side: &str| pointing_tip_at(&rig, &format!(r#"location="forehead" side="{side}""#));
    let (at, beside) = (tip("right_at"), tip("right_beside"));
    // The tiny avatar's right forehead site is 2.5 cm right of its centre one.
    assert!(
        (at.x - beside.x - 0.025).abs() < 0.005,
        "beside the forehead the index tip is at {beside}, at its right side at {at}"
    );
}

#[test]
fn a_long_approach_from_rest_keeps_the_targetted_slow_start() {
    let rig = rig();
    // 60 cm from rest to the chin in a 270 ms sign: too fast for the targetted profile's peak.
    let sigml = br#"<sigml><hamgestural_sign gloss="T"><sign_manual>
        <handconfig handshape="flat" extfidir="u" palmor="l"/>
        <location_bodyarm location="chin"/>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let span = &s.clip.signs[0];
    let at = |u: f32| wrist_at(&rig, &s.clip, span.start + u * (span.end - span.start));
    let (from, to) = (at(0.0), at(1.0));
    let way = (to - from).length();
    assert!(way > 0.5, "the approach is {way} m");
    // Still slow at 30 % of the time, as Animgen's (a smoothstep would be 22 % of the way).
    let early = (at(0.3) - from).length() / way;
    assert!(
        early < 0.18,
        "at 30 % of the time the wrist is {early} of the way"
    );
    // And no frame step above the limit.
    let steps = (1..=27).map(|i| (at(i as f32 / 27.0) - at((i - 1) as f32 / 27.0)).length());
    let fastest = steps.fold(0.0_f32, f32::max) * 27.0 / 6.75;
    assert!(fastest < 0.15, "a frame step of {fastest} m");
}

#[test]
fn the_first_handshape_is_taken_well_ahead_of_the_wrist() {
    let rig = rig();
    for motion in ["", r#"<directedmotion direction="u"/>"#] {
        let sigml = format!(
            r#"<sigml><hamgestural_sign gloss="T"><sign_manual>
            <handconfig handshape="flat" extfidir="u" palmor="l"/>
            <location_bodyarm location="chest"/>{motion}
          </sign_manual></hamgestural_sign></sigml>"#
        );
        let parsed = signcast_sigml::parse(sigml.as_bytes());
        // The hand comes from a bent handshape (the tiny avatar's own is its rest one).
        let mut from = rig.wait.clone();
        for q in &mut from[0].fingers {
            *q = Quat::from_rotation_z(1.2) * *q;
        }
        let (items, _, _, _) =
            signcast_synth::sequence::plan_sign(&rig, &parsed.document.signs[0], 0.0, &from)
                .unwrap();
        let first = &items[0];
        let at = |t: f32| first.eval(first.start() + t * (first.end() - first.start()));
        let bent = |t: f32| -> f32 {
            let (a, b) = (at(t), at(1.0));
            a.fingers
                .iter()
                .zip(&b.fingers)
                .map(|(p, q)| p.angle_between(*q))
                .sum()
        };
        let (shaped, moved) = (
            1.0 - bent(0.25) / bent(0.0),
            (at(0.25).wrist - at(0.0).wrist).length() / (at(1.0).wrist - at(0.0).wrist).length(),
        );
        // A quarter into the transition (targetted, or lax before motions) the fingers are far
        // further on their way to the handshape than the wrist on its.
        assert!(
            shaped > moved + 0.3,
            "{motion:?}: {shaped} of the handshape, {moved} of the way after a quarter"
        );
    }
}

#[test]
fn a_handshape_changing_on_the_way_leads_the_wrist_and_one_in_place_does_not() {
    use signcast_synth::motion::{Item, Path, Stroke};
    use signcast_synth::posture::HandPose;
    use signcast_synth::timing::Profile;
    let pose = |x: f32, bend: f32| HandPose {
        wrist: Vec3::new(x, 0.0, 0.3),
        rot: Quat::IDENTITY,
        fingers: vec![Quat::from_rotation_z(bend); 3],
    };
    let stroke = |to_x: f32, bend: f32| {
        Item::Stroke(Stroke::new(
            0.0,
            1.0,
            pose(0.0, 0.0),
            pose(to_x, bend),
            Path::Line,
            Profile::Targetted,
        ))
    };
    // The share of the handshape change made a quarter of the way into the item.
    let shaped = |item: &Item| item.eval(0.25).fingers[0].angle_between(Quat::IDENTITY) / 1.2;
    let in_place = shaped(&stroke(0.0, 1.2));
    let on_the_way = shaped(&stroke(0.2, 1.2));
    let beside_a_move = shaped(&Item::par(
        0.0,
        1.0,
        pose(0.0, 0.0),
        vec![vec![stroke(0.0, 1.2)], vec![stroke(0.2, 0.0)]],
    ));
    assert!(
        in_place < 0.15 && on_the_way > 0.4 && beside_a_move > 0.4,
        "after a quarter: {in_place} in place, {on_the_way} on the way, {beside_a_move} beside a move"
    );
}

#[test]
fn a_posture_change_beside_a_movement_keeps_the_palm_centre_alone_the_wrist() {
    let rig = rig();
    let start = r#"><handconfig handshape="flat" extfidir="u" palmor="l"/>
        <location_bodyarm location="chest"/>"#;
    let turn = r#"<tgt_motion><changeposture/><handconfig extfidir="l" palmor="d"/></tgt_motion>"#;
    let moved = site_at_end(
        &rig,
        &format!(r#"{start}<directedmotion direction="r"/>"#),
        "H-RP",
    );
    let beside =
        format!(r#"{start}<par_motion>{turn}<directedmotion direction="r"/></par_motion>"#);
    let palm = site_at_end(&rig, &beside, "H-RP");
    // Turning the fingers from up to across beside the move leaves the palm centre where the
    // move alone takes it (keeping the wrist would drop it by half a hand).
    assert!(
        (palm - moved).length() < 0.01,
        "the turned hand's palm centre ends at {palm}, the unturned one's at {moved}"
    );
    // On its own the same change turns the hand about the wrist.
    let wrist = |manual: &str| {
        let sigml = format!(
            r#"<sigml><hamgestural_sign gloss="T"><sign_manual {manual}</sign_manual></hamgestural_sign></sigml>"#
        );
        let s = synthesize_checked(&rig, sigml.as_bytes());
        wrist_at(&rig, &s.clip, s.clip.signs[0].end)
    };
    let (still, turned) = (wrist(start), wrist(&format!("{start}{turn}")));
    assert!(
        (still - turned).length() < 0.01,
        "the wrist turning on its own ends at {turned}, before at {still}"
    );
}

/// How far in front of the other the dominant wrist is when it is furthest forward, in a left/
/// right symmetric, out-of-phase sign with `motions` from the chest.
fn out_of_phase_lead(rig: &Rig, motions: &str) -> f32 {
    let sigml = format!(
        r#"<sigml><hamgestural_sign gloss="T">
      <sign_manual both_hands="true" lr_symm="true" outofphase="true">
        <handconfig handshape="flat" extfidir="o" palmor="l"/>
        <location_bodyarm location="chest"/>{motions}
      </sign_manual></hamgestural_sign></sigml>"#
    );
    let s = synthesize_checked(rig, sigml.as_bytes());
    let span = &s.clip.signs[0];
    let mut front = (f32::MIN, 0.0);
    let mut t = span.start;
    while t < span.end {
        let w = rig.sk.world(&s.clip.sample(t).rotations);
        let (d, n) = (w.pos[rig.sk.arms[0].wrist], w.pos[rig.sk.arms[1].wrist]);
        if d.z > front.0 {
            front = (d.z, d.z - n.z);
        }
        t += 0.01;
    }
    front.1
}

#[test]
fn out_of_phase_hands_circle_half_a_turn_apart() {
    let rig = rig();
    // A circle about the left/right axis: when the dominant hand is at its far side the other
    // is at its near side, a diameter behind (backwards it would be level with it).
    let lead = out_of_phase_lead(&rig, r#"<circularmotion axis="l"/>"#);
    assert!(lead > 0.1, "the dominant wrist leads by {lead:.3} m");
}

#[test]
fn out_of_phase_hands_circle_half_a_turn_apart_beside_a_posture_change() {
    let rig = rig();
    let lead = out_of_phase_lead(
        &rig,
        r#"<par_motion><circularmotion axis="l"/>
          <tgt_motion><changeposture/><handconfig handshape="fist"/></tgt_motion></par_motion>"#,
    );
    assert!(lead > 0.1, "the dominant wrist leads by {lead:.3} m");
}

#[test]
fn of_parallel_targets_at_locations_the_last_places_the_hand() {
    let rig = rig();
    let manual = |first: &str| {
        format!(
            r#"><handconfig handshape="flat" extfidir="u" palmor="l"/>
        <location_bodyarm location="chest"/>
        <par_motion>
          <tgt_motion><changeposture/><handconfig handshape="fist"/>{first}</tgt_motion>
          <tgt_motion><directedmotion direction="d"/><location_bodyarm location="chest"/></tgt_motion>
        </par_motion>"#
        )
    };
    let both = site_at_end(
        &rig,
        &manual(r#"<location_bodyarm location="chin"/>"#),
        "H-RP",
    );
    let last = site_at_end(&rig, &manual(""), "H-RP");
    // The hand ends at the chest as if the first target had no location, not moved up to
    // the chin as well.
    assert!(
        (both - last).length() < 0.01,
        "the palm centre ends at {both}, with only the last location at {last}"
    );
}

#[test]
fn an_arc_moving_in_bows_to_the_same_side_as_moving_out() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T"><sign_manual>
        <handconfig handshape="flat" extfidir="o" palmor="d"/>
        <location_bodyarm location="chest"/>
        <directedmotion direction="i" curve="l"/>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let end = wrist_at(&rig, &s.clip, s.clip.signs[0].end);
    // The approach from rest comes from the right; only the arc's bow takes the wrist further
    // left than where it ends.
    let left = wrist_path(&rig, &s.clip)
        .iter()
        .fold(f32::MIN, |left, p| left.max(p.x));
    assert!(
        left - end.x > 0.01,
        "moving in with an arc to the left the wrist goes {:.3} m left of its end",
        left - end.x
    );
}

#[test]
fn both_hands_moving_to_a_central_site_come_no_further_apart() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T"><sign_manual both_hands="true">
        <handconfig handshape="finger2345" thumbpos="out" extfidir="u" palmor="u"/>
        <location_bodyarm location="shoulders" contact="touch"/>
        <tgt_motion>
          <directedmotion direction="d"/>
          <location_bodyarm location="stomach"/>
        </tgt_motion>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    // At the shoulders the wrist is at its highest.
    let top = wrist_path(&rig, &s.clip)
        .into_iter()
        .reduce(|top, p| if p.y > top.y { p } else { top })
        .expect("the sign lasts");
    let end = wrist_at(&rig, &s.clip, s.clip.signs[0].end);
    assert!(
        (end.x - top.x).abs() < 0.01,
        "touching the shoulders the wrist is at x {:.3}, in front of the stomach at {:.3}",
        top.x,
        end.x
    );
}

#[test]
fn a_later_constellation_at_a_location_puts_the_hands_side_by_side() {
    let rig = rig();
    let sigml = br#"<sigml><hamgestural_sign gloss="T">
      <sign_manual both_hands="true" lr_symm="true">
        <handconfig handshape="flat" extfidir="o" palmor="d"/>
        <location_bodyarm location="stomach"/>
        <tgt_motion>
          <directedmotion direction="u"/>
          <handconstellation contact="touch"><location_bodyarm location="chest"/></handconstellation>
        </tgt_motion>
      </sign_manual></hamgestural_sign></sigml>"#;
    let s = synthesize_checked(&rig, sigml);
    let span = &s.clip.signs[0];
    let w = rig.sk.world(&s.clip.sample(span.end).rotations);
    let (d, n) = (w.pos[rig.sk.arms[0].wrist], w.pos[rig.sk.arms[1].wrist]);
    // Each wrist a hand's half width off the middle on its own side, not both palms on the
    // chest's point.
    assert!(
        d.x < -0.03 && n.x > 0.03,
        "the dominant wrist ends at x {:.3}, the other at {:.3}",
        d.x,
        n.x
    );
}

/// The least forward component of the dominant fingers' direction after the first third of
/// the sign (the change of orientation, not the approach from rest).
fn fingers_least_forward(rig: &Rig, sigml: &str) -> f32 {
    let s = synthesize_checked(rig, sigml.as_bytes());
    let d = s.clip.duration;
    (10..=30)
        .map(|i| {
            let pose = s.clip.sample(d * i as f32 / 30.0);
            let w = rig.sk.world(&pose.rotations);
            (w.rot[rig.sk.arms[0].wrist] * Vec3::X).z
        })
        .fold(f32::INFINITY, f32::min)
}

#[test]
fn a_hand_turning_from_in_left_to_in_right_turns_through_out_as_animgen_does() {
    // Either end is less than half a turn from the neutral orientation (fingers out), on
    // either side of it: the hand turns back through out, the long way (measured on `deaf`,
    // `any`, `us`), not the short way through fingers pointing in.
    let rig = rig();
    for palm in ["u", "d"] {
        let sigml = format!(
            r#"<sigml><hamgestural_sign gloss="t"><sign_manual>
        <handconfig handshape="flat" extfidir="il" palmor="{palm}"/>
        <location_bodyarm location="chest"/>
        <tgt_motion><changeposture/><handconfig extfidir="ir"/></tgt_motion>
        </sign_manual></hamgestural_sign></sigml>"#
        );
        let z = fingers_least_forward(&rig, &sigml);
        assert!(
            z > -0.75,
            "palm {palm}: the fingers point in as far as {z:.3}"
        );
    }
}
