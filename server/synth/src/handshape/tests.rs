use glam::{Quat, Vec3};
use signcast_avatar::xml::Element;
use signcast_sigml::document::{
    Bend, BendName, CeeOpening, Digits, HandConfig, Handshape, Splay, ThumbName, ThumbPos,
};

use super::testing::{skeleton, tables};
use super::*;

fn hands() -> Hands {
    Hands::new(&tables(), &skeleton(), None).unwrap()
}

fn shape(h: Handshape) -> HandConfig {
    HandConfig {
        handshape: Some(h),
        ..HandConfig::default()
    }
}

fn angle(q: Quat) -> f32 {
    q.angle_between(Quat::IDENTITY).to_degrees()
}

/// Index into [`JOINTS`].
fn j(name: &str) -> usize {
    JOINTS.iter().position(|n| *n == name).unwrap()
}

/// Direction of a finger's proximal phalanx in the wrist frame.
fn base_dir(hands: &Hands, pose: &HandPose, side: Side, finger: &str) -> Vec3 {
    let sk = skeleton();
    let mc = sk
        .joint(&format!(
            "{}MC{}",
            side.letter(),
            ["IF", "MF", "RF", "PF"]
                .iter()
                .position(|f| *f == finger)
                .unwrap()
                + 2
        ))
        .unwrap();
    let _ = hands;
    mc.rotation * pose.rotations[j(&format!("{finger}1"))] * Vec3::X
}

const FINGERS: [&str; 4] = ["IF", "MF", "RF", "PF"];

#[test]
fn fist_bends_every_finger_joint_past_60_degrees() {
    let p = hands()
        .hand_pose(&shape(Handshape::Fist), Side::Right)
        .unwrap();
    for f in FINGERS {
        for n in ["1", "2", "3"] {
            let a = angle(p.rotations[j(&format!("{f}{n}"))]);
            assert!(a > 60.0, "{f}{n} bends only {a}°");
        }
    }
}

#[test]
fn flat_hand_is_straight() {
    let h = hands();
    let p = h.hand_pose(&shape(Handshape::Flat), Side::Right).unwrap();
    for f in FINGERS {
        for n in ["2", "3"] {
            assert!(angle(p.rotations[j(&format!("{f}{n}"))]) < 0.5);
        }
        // The proximal phalanx lies in the palm plane (no flexion towards the palm, +Y).
        let d = base_dir(&h, &p, Side::Right, f);
        assert!(d.y.abs() < 0.05, "{f} base points {d}");
    }
}

#[test]
fn finger2_has_index_straight_and_the_others_flexed() {
    let p = hands()
        .hand_pose(&shape(Handshape::Finger2), Side::Right)
        .unwrap();
    for n in ["2", "3"] {
        assert!(angle(p.rotations[j(&format!("IF{n}"))]) < 0.5);
    }
    for f in ["MF", "RF", "PF"] {
        assert!(angle(p.rotations[j(&format!("{f}2"))]) > 60.0);
    }
}

#[test]
fn spread_fans_adjacent_fingers_apart() {
    let h = hands();
    let spread = h
        .hand_pose(&shape(Handshape::Finger2345), Side::Right)
        .unwrap();
    let flat = h.hand_pose(&shape(Handshape::Flat), Side::Right).unwrap();
    let gap = |p: &HandPose, a: &str, b: &str| {
        base_dir(&h, p, Side::Right, a)
            .angle_between(base_dir(&h, p, Side::Right, b))
            .to_degrees()
    };
    for (a, b) in [("IF", "MF"), ("MF", "RF"), ("RF", "PF")] {
        assert!(
            gap(&spread, a, b) > gap(&flat, a, b) + 3.0,
            "{a}-{b} not spread"
        );
    }
    // The index moves towards the thumb (+Z for the right hand), the little finger away.
    assert!(base_dir(&h, &spread, Side::Right, "IF").z > base_dir(&h, &flat, Side::Right, "IF").z);
    assert!(base_dir(&h, &spread, Side::Right, "PF").z < base_dir(&h, &flat, Side::Right, "PF").z);
}

#[test]
fn thumb_positions_differ() {
    let h = hands();
    let mut poses = Vec::new();
    for t in [
        None,
        Some(ThumbName::Out),
        Some(ThumbName::Across),
        Some(ThumbName::Opposed),
    ] {
        let c = HandConfig {
            thumbpos: t.map(ThumbPos::Named),
            ..shape(Handshape::Flat)
        };
        poses.push(h.hand_pose(&c, Side::Right).unwrap().rotations[0]);
    }
    for a in 0..poses.len() {
        for b in a + 1..poses.len() {
            assert!(
                poses[a].angle_between(poses[b]).to_degrees() > 10.0,
                "thumb {a} = {b}"
            );
        }
    }
}

#[test]
fn thumb_vector_elements_4_and_5_bend_the_thumb_middle_and_end_joints() {
    let h = hands();
    let mut p = ShapeParams {
        fingers: [[0.0; 4]; 4],
        thumb: [0.0; 5],
    };
    let rest = h.pose(&p, Side::Right);
    p.thumb[3] = 2.0;
    p.thumb[4] = 4.0;
    let bent = h.pose(&p, Side::Right);
    let lim = 1.6f32.to_degrees();
    let d2 = rest.rotations[1]
        .angle_between(bent.rotations[1])
        .to_degrees();
    let d3 = rest.rotations[2]
        .angle_between(bent.rotations[2])
        .to_degrees();
    assert!((d2 - lim / 2.0).abs() < 0.1, "TH2 turned {d2}°");
    assert!((d3 - lim).abs() < 0.1, "TH3 turned {d3}°");
    assert!(rest.rotations[0].angle_between(bent.rotations[0]) < 1e-4);
}

#[test]
fn mainbend_round_bends_the_flat_hand_by_half() {
    let c = HandConfig {
        mainbend: Some(Bend::Named(BendName::Round)),
        ..shape(Handshape::Flat)
    };
    let p = hands().hand_pose(&c, Side::Right).unwrap();
    assert!((angle(p.rotations[j("MF2")]) - 1.8f32.to_degrees() / 2.0).abs() < 0.1);
    assert!((angle(p.rotations[j("MF3")]) - 1.4f32.to_degrees() / 2.0).abs() < 0.1);
}

#[test]
fn exempted_digits_keep_their_bend_and_bend_n_overrides() {
    let h = hands();
    let c = HandConfig {
        mainbend: Some(Bend::Named(BendName::Hooked)),
        exempteddigits: Digits::new(&[3]),
        bend: [None, None, None, None, Some(Bend::Code([0, 0, 4]))],
        ..shape(Handshape::Flat)
    };
    let p = h.params(&c).unwrap();
    assert_eq!(p.fingers[0][..3], [0.0, 4.0, 4.0]);
    assert_eq!(p.fingers[1][..3], [0.0, 0.0, 0.0]);
    assert_eq!(p.fingers[3][..3], [0.0, 0.0, 4.0]);
}

#[test]
fn specialfingers_selects_the_extended_finger() {
    let c = HandConfig {
        specialfingers: Digits::new(&[5]),
        ..shape(Handshape::Finger2)
    };
    let p = hands().params(&c).unwrap();
    assert_eq!(p.fingers[3][..3], [0.0, 0.0, 0.0]);
    assert_eq!(p.fingers[0][..3], [4.0, 4.0, 4.0]);
}

#[test]
fn cee_opening_changes_the_finger_base_bend() {
    let h = hands();
    let base = h.params(&shape(Handshape::CeeAll)).unwrap();
    let slack = h
        .params(&HandConfig {
            ceeopening: Some(CeeOpening::Slack),
            ..shape(Handshape::CeeAll)
        })
        .unwrap();
    let tight = h
        .params(&HandConfig {
            ceeopening: Some(CeeOpening::Tight),
            ..shape(Handshape::CeeAll)
        })
        .unwrap();
    assert!(slack.fingers[1][0] < base.fingers[1][0]);
    assert!(tight.fingers[1][0] > base.fingers[1][0]);
}

#[test]
fn between_is_midway() {
    let h = hands();
    let fist = h.params(&shape(Handshape::Fist)).unwrap();
    let flat = h.params(&shape(Handshape::Flat)).unwrap();
    let between = h
        .params(&HandConfig {
            second_handshape: Some(Handshape::Flat),
            ..shape(Handshape::Fist)
        })
        .unwrap();
    assert_eq!(between, fist.blend(&flat, 0.5));
    assert!(between.fingers[0][1] > 1.0 && between.fingers[0][1] < 3.0);
}

#[test]
fn blend_at_0_and_1_gives_the_endpoints() {
    let h = hands();
    let a = h.hand_pose(&shape(Handshape::Fist), Side::Left).unwrap();
    let b = h
        .hand_pose(&shape(Handshape::PinchAll), Side::Left)
        .unwrap();
    for (s, want) in [(0.0, &a), (1.0, &b)] {
        let got = a.blend(&b, s);
        for (g, w) in got.rotations.iter().zip(&want.rotations) {
            assert!(g.angle_between(*w) < 1e-3);
        }
    }
    let mid = a.blend(&b, 0.5);
    let i = j("IF2");
    let (da, db) = (
        mid.rotations[i].angle_between(a.rotations[i]),
        mid.rotations[i].angle_between(b.rotations[i]),
    );
    assert!((da - db).abs() < 1e-3 && da > 0.1);
}

#[test]
fn left_hand_mirrors_the_right() {
    // The test skeleton's left hand is the exact mirror of its right hand.
    let h = hands();
    for shape_ in [
        Handshape::Fist,
        Handshape::Finger23Spread,
        Handshape::Pinch12,
        Handshape::Cee12Open,
    ] {
        let c = HandConfig {
            thumbpos: Some(ThumbPos::Named(ThumbName::Across)),
            ..shape(shape_)
        };
        let r = h.hand_pose(&c, Side::Right).unwrap();
        let l = h.hand_pose(&c, Side::Left).unwrap();
        for (a, b) in r.rotations.iter().zip(&l.rotations) {
            let m = Quat::from_xyzw(-a.x, a.y, -a.z, a.w);
            assert!(m.angle_between(*b) < 2e-3, "{shape_:?}: {m} vs {b}");
        }
    }
}

#[test]
fn unknown_values_are_errors() {
    let h = hands();
    assert_eq!(
        h.params(&HandConfig::default()),
        Err(HandshapeError::NoHandshape)
    );
    let mut t = tables();
    t.handshapes.retain(|s| s.name != "cee12");
    let h2 = Hands::new(&t, &skeleton(), None).unwrap();
    assert!(matches!(
        h2.params(&shape(Handshape::Cee12)),
        Err(HandshapeError::UnknownHandshape(n)) if n == "cee12"
    ));
    let mut t = tables();
    t.classes.retain(|c| c.name != "splay");
    let h3 = Hands::new(&t, &skeleton(), None).unwrap();
    assert!(matches!(
        h3.params(&shape(Handshape::Finger2345)),
        Err(HandshapeError::UnknownClass { .. })
    ));
    let mut sk = skeleton();
    sk.joints.retain(|j| j.name != "LRF2");
    assert_eq!(
        Hands::new(&tables(), &sk, None).unwrap_err(),
        HandshapeError::MissingJoint("LRF2".into())
    );
}

#[test]
fn rest_pose_comes_from_the_wait_gesture() {
    let hc = |attrs: &[(&str, &str)]| {
        attrs
            .iter()
            .fold(Element::new("handconfig"), |e, (k, v)| e.with_attr(*k, *v))
    };
    let wait = Element::new("waitgesture").with_child(
        Element::new("hamgestural_sign").with_child(
            Element::new("sign_manual")
                .with_child(hc(&[("extfidir", "ddool")]))
                .with_child(hc(&[("handshape", "fist"), ("bend1", "0 0 0 2 2")])),
        ),
    );
    let h = Hands::new(&tables(), &skeleton(), Some(&wait)).unwrap();
    assert_eq!(h.rest_params().thumb, [0.0, 0.0, 0.0, 2.0, 2.0]);
    assert_eq!(h.rest_params().fingers[0], [4.0, 4.0, 4.0, 0.0]);
    assert_eq!(
        h.rest_pose(Side::Right),
        h.pose(h.rest_params(), Side::Right)
    );
    // Without a wait gesture: a relaxed flat hand, every finger joint bent one unit.
    assert_eq!(hands().rest_params().fingers[2][..3], [1.0, 1.0, 1.0]);
    // A wait gesture without a handshape cannot be made.
    let empty = Element::new("waitgesture");
    assert!(matches!(
        Hands::new(&tables(), &skeleton(), Some(&empty)),
        Err(HandshapeError::Rest(_))
    ));
    // The relaxed `nondominant` base form is the rest hand.
    assert_eq!(
        h.params(&shape(Handshape::Nondominant)).unwrap(),
        *h.rest_params()
    );
}

#[test]
fn splay_attribute_closes_or_spreads() {
    let h = hands();
    let closed = h
        .params(&HandConfig {
            splay: Some(Splay(0)),
            ..shape(Handshape::Finger2345)
        })
        .unwrap();
    assert!(closed.fingers.iter().all(|f| f[3] == 0.0));
    let wide = h
        .params(&HandConfig {
            splay: Some(Splay(2)),
            ..shape(Handshape::Flat)
        })
        .unwrap();
    assert!(wide.fingers.iter().all(|f| f[3] == 4.0));
}

#[test]
fn overlay_keeps_orientation_and_replaces_the_shape() {
    use signcast_sigml::document::Direction8;
    let a = HandConfig {
        palmor: Some(Direction8::Down),
        mainbend: Some(Bend::Named(BendName::Round)),
        ..shape(Handshape::Flat)
    };
    let b = shape(Handshape::Fist);
    let c = overlay(&a, &b);
    assert_eq!(c.handshape, Some(Handshape::Fist));
    assert_eq!(c.mainbend, None);
    assert_eq!(c.palmor, Some(Direction8::Down));
    let d = overlay(
        &a,
        &HandConfig {
            thumbpos: Some(ThumbPos::Named(ThumbName::Out)),
            ..HandConfig::default()
        },
    );
    assert_eq!(d.mainbend, a.mainbend);
    assert_eq!(d.thumbpos, Some(ThumbPos::Named(ThumbName::Out)));
}

#[test]
fn shape_progress_rises_from_0_to_1() {
    assert_eq!(shape_progress(0.0, 20.0), 0.0);
    assert_eq!(shape_progress(-1.0, 20.0), 0.0);
    let a = shape_progress(0.04, 20.0);
    let b = shape_progress(0.08, 20.0);
    assert!(a > 0.5 && a < 0.6 && b > a && b < 1.0);
    assert!(shape_progress(1.0, 20.0) > 0.999);
    // A zero or invalid rate jumps straight to the target.
    assert_eq!(shape_progress(0.01, 0.0), 1.0);
}

#[test]
fn changing_pose_blends_parameters_from_start_to_target() {
    let h = hands();
    let a = h.params(&shape(Handshape::Flat)).unwrap();
    let b = h.params(&shape(Handshape::Fist)).unwrap();
    let close = |x: &HandPose, y: &HandPose| {
        x.rotations
            .iter()
            .zip(&y.rotations)
            .all(|(p, q)| p.angle_between(*q) < 2e-3)
    };
    assert!(close(
        &h.changing_pose(&a, &b, 0.0, Side::Right),
        &h.pose(&a, Side::Right)
    ));
    assert!(close(
        &h.changing_pose(&a, &b, 5.0, Side::Right),
        &h.pose(&b, Side::Right)
    ));
    let s = shape_progress(0.05, h.shape_rate());
    assert!(close(
        &h.changing_pose(&a, &b, 0.05, Side::Left),
        &h.pose(&a.blend(&b, s), Side::Left)
    ));
    assert_eq!(h.shape_rate(), DEFAULT_SHAPE_RATE);
}

#[test]
fn non_finite_table_numbers_are_errors() {
    let mut t = tables();
    t.finger_limits[2].midjoint = f32::NAN;
    assert!(matches!(
        Hands::new(&t, &skeleton(), None),
        Err(HandshapeError::BadValue { .. })
    ));
    let mut t = tables();
    if let Some(h) = t.handshapes.iter_mut().find(|h| h.name == "fist") {
        h.ordinary_bends.0[1] = f32::INFINITY;
    }
    let h = Hands::new(&t, &skeleton(), None).unwrap();
    assert!(matches!(
        h.params(&shape(Handshape::Fist)),
        Err(HandshapeError::BadValue { .. })
    ));
}
