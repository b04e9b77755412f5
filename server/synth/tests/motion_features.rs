//! Motion features of Gestural SiGML that change a motion's shape: elliptical circles, size
//! changes (spirals, growing zigzags, growing repetitions), brushing contact, moving
//! repetitions. Each motion is planned for the dominant hand of the built-in test skeleton and
//! its wrist path sampled from the planned items.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::Vec3;
use signcast_sigml::document::{
    BodyLocation, BodySite, Direction, Direction8, HandConfig, Handshape, Location, Motion,
};
use signcast_synth::motion::{Item, Planner, State, eval_items};
use signcast_synth::posture::{self, HandPose};
use signcast_synth::skeleton::Hand;
use signcast_synth::{Rig, Settings};

fn rig() -> Rig {
    Rig::from_parts(
        signcast_synth::testing::tiny_skeleton(),
        &Settings::default(),
    )
    .unwrap()
}

fn planner(rig: &Rig) -> Planner<'_> {
    Planner::new(&rig.parts(), Hand::Dominant)
}

/// The first motion of a sign whose manual part is `motion_xml` after a flat hand.
fn motion(motion_xml: &str) -> Motion {
    let xml = format!(
        r#"<sigml><hamgestural_sign gloss="t"><sign_manual>
        <handconfig handshape="flat" extfidir="o" palmor="d"/>
        {motion_xml}
        </sign_manual></hamgestural_sign></sigml>"#
    );
    let parsed = signcast_sigml::parse(xml.as_bytes());
    let manual = parsed.document.signs[0].manual.clone().unwrap();
    manual.motions[0].clone()
}

fn start_state(rig: &Rig) -> State {
    let cfg = HandConfig {
        handshape: Some(Handshape::Flat),
        extfidir: Some(Direction::Out),
        palmor: Some(Direction8::Down),
        ..HandConfig::default()
    };
    State {
        pose: HandPose {
            // In front of the chest, right of the middle.
            wrist: Vec3::new(-0.08, 0.25, 0.35),
            rot: posture::hand_rotation(&rig.sk, Hand::Dominant, &cfg, false),
            fingers: posture::finger_rotations(&rig.shaper, Hand::Dominant, &cfg),
        },
        cfg,
        place: None,
    }
}

/// A planned motion: its items, start state and duration.
struct Plan {
    items: Vec<Item>,
    start: HandPose,
    duration: f32,
}

impl Plan {
    fn new(rig: &Rig, m: &Motion) -> Plan {
        Plan::from(rig, m, start_state(rig).pose.wrist)
    }

    /// Planned with the wrist starting at `wrist`.
    fn from(rig: &Rig, m: &Motion, wrist: Vec3) -> Plan {
        let p = planner(rig);
        let mut st = start_state(rig);
        st.pose.wrist = wrist;
        let start = st.pose.clone();
        let mut t = 0.0;
        let mut items = Vec::new();
        p.plan(m, &mut st, &mut t, &mut items);
        Plan {
            items,
            start,
            duration: t,
        }
    }

    fn wrist(&self, t: f32) -> Vec3 {
        eval_items(&self.items, t, &self.start).wrist
    }

    /// The wrist at `n + 1` evenly spaced times over `[a, b]`.
    fn samples(&self, a: f32, b: f32, n: usize) -> Vec<Vec3> {
        (0..=n)
            .map(|i| self.wrist(a + (b - a) * i as f32 / n as f32))
            .collect()
    }
}

/// max − min of the samples' projections on `dir`.
fn extent(ps: &[Vec3], dir: Vec3) -> f32 {
    let d: Vec<f32> = ps.iter().map(|p| p.dot(dir)).collect();
    d.iter().copied().fold(f32::MIN, f32::max) - d.iter().copied().fold(f32::MAX, f32::min)
}

fn circle_extents(xml: &str) -> (f32, f32, f32) {
    let rig = rig();
    let plan = Plan::new(&rig, &motion(xml));
    let ps = plan.samples(0.0, plan.duration, 400);
    (
        extent(&ps, Vec3::X),
        extent(&ps, Vec3::Y),
        extent(&ps, Vec3::Z),
    )
}

#[test]
fn an_ellipse_is_longer_along_its_direction_by_its_aspect() {
    let (x, y, z) = circle_extents(r#"<circularmotion axis="o"/>"#);
    assert!((x / y - 1.0).abs() < 0.02, "a circle is round: {x} {y}");
    assert!(z < 1e-4);

    let (x, y, _) = circle_extents(r#"<circularmotion axis="o" ellipse_direction="h"/>"#);
    assert!((x / y - 2.0).abs() < 0.05, "h: {x} / {y}");
    let (x, y, _) = circle_extents(r#"<circularmotion axis="o" ellipse_direction="v"/>"#);
    assert!((y / x - 2.0).abs() < 0.05, "v: {y} / {x}");
    let (x, y, _) =
        circle_extents(r#"<circularmotion axis="o" ellipse_direction="h" ellipse_size="big"/>"#);
    assert!((x / y - 3.0).abs() < 0.08, "big: {x} / {y}");

    // Rising to the (signer's) right: long along up-right, −X being the right.
    let rig = rig();
    let plan = Plan::new(
        &rig,
        &motion(r#"<circularmotion axis="o" ellipse_direction="ur"/>"#),
    );
    let ps = plan.samples(0.0, plan.duration, 400);
    let ur = Vec3::new(-1.0, 1.0, 0.0).normalize();
    let ul = Vec3::new(1.0, 1.0, 0.0).normalize();
    assert!((extent(&ps, ur) / extent(&ps, ul) - 2.0).abs() < 0.05);

    // A horizontal circle's vertical ellipse runs out from the body.
    let (x, y, z) = circle_extents(r#"<circularmotion axis="u" ellipse_direction="v"/>"#);
    assert!(y < 1e-4 && (z / x - 2.0).abs() < 0.05, "{x} {y} {z}");
}

/// Across the spiral through its centre at the start and half-way: the first chord spans
/// the radius at 0 and ½, the second the radius at ½ and 1.
fn spiral_chords(xml: &str) -> (f32, f32) {
    let rig = rig();
    let plan = Plan::new(&rig, &motion(xml));
    let d = plan.duration;
    let (a, b, c) = (plan.wrist(0.0), plan.wrist(0.5 * d), plan.wrist(d));
    ((b - a).length(), (c - b).length())
}

#[test]
fn a_circle_that_grows_or_shrinks_is_a_spiral() {
    let (first, second) = spiral_chords(r#"<circularmotion axis="o"/>"#);
    assert!((second / first - 1.0).abs() < 1e-3);
    // The radius runs from ½ to 1½ of the circle's (normal): (1 + 1.5) / (0.5 + 1).
    let (first, second) = spiral_chords(r#"<circularmotion axis="o" incrdecr="increasing"/>"#);
    assert!(
        (second / first - 2.5 / 1.5).abs() < 0.02,
        "{first} {second}"
    );
    let (first, second) = spiral_chords(r#"<circularmotion axis="o" incrdecr="decreasing"/>"#);
    assert!(
        (second / first - 1.5 / 2.5).abs() < 0.02,
        "{first} {second}"
    );
    let (first, second) =
        spiral_chords(r#"<circularmotion axis="o" incrdecr="increasing" incrdecr_size="small"/>"#);
    assert!(
        (second / first - 2.25 / 1.75).abs() < 0.02,
        "{first} {second}"
    );
    // The distance from the centre grows all the way round.
    let rig = rig();
    let plan = Plan::new(
        &rig,
        &motion(r#"<circularmotion axis="o" incrdecr="increasing" ellipse_direction="h"/>"#),
    );
    let (first, second) = {
        let d = plan.duration;
        let (a, b, c) = (plan.wrist(0.0), plan.wrist(0.5 * d), plan.wrist(d));
        ((b - a).length(), (c - b).length())
    };
    assert!(second > 1.5 * first, "an elliptical spiral grows too");
}

/// The largest distance from the straight line through the motion's ends, over the first and
/// the last sixth of the motion (each holds one crest of its three waves).
fn zigzag_amplitudes(xml: &str) -> (f32, f32) {
    let rig = rig();
    let plan = Plan::new(&rig, &motion(xml));
    let d = plan.duration;
    let (a, b) = (plan.wrist(0.0), plan.wrist(d));
    let along = (b - a).normalize();
    let off = |p: Vec3| {
        let v = p - a;
        (v - along * v.dot(along)).length()
    };
    let first = plan.samples(0.0, d / 6.0, 200);
    let last = plan.samples(5.0 * d / 6.0, d, 200);
    let peak = |ps: &[Vec3]| ps.iter().map(|p| off(*p)).fold(0.0, f32::max);
    (peak(&first), peak(&last))
}

#[test]
fn a_zigzag_that_grows_or_shrinks_changes_its_amplitude_along_the_way() {
    for style in ["wavy", "zigzag"] {
        let (a, b) = zigzag_amplitudes(&format!(
            r#"<directedmotion direction="u" zigzag_style="{style}"/>"#
        ));
        assert!((b / a - 1.0).abs() < 0.02, "{style}: {a} {b}");
        let (a, b) = zigzag_amplitudes(&format!(
            r#"<directedmotion direction="u" zigzag_style="{style}" zigzag_incrdecr="increasing"/>"#
        ));
        assert!(b > 2.0 * a, "{style} increasing: {a} {b}");
        // The converter's spelling means the same.
        let (a, b) = zigzag_amplitudes(&format!(
            r#"<directedmotion direction="u" zigzag_style="{style}" incrdecr="decreasing"/>"#
        ));
        assert!(a > 2.0 * b, "{style} decreasing: {a} {b}");
    }
}

/// The wrist that puts the hand on `loc` in the start posture.
fn brushing_wrist(rig: &Rig, loc: BodyLocation) -> Vec3 {
    let p = planner(rig);
    let st = start_state(rig);
    let target = p.target_of(&Location::BodyArm(loc)).unwrap();
    p.wrist_for(&target, st.pose.rot, &st.pose.fingers, &st.cfg)
}

fn nearest(ps: &[Vec3], w: Vec3) -> f32 {
    ps.iter()
        .map(|p| (*p - w).length())
        .fold(f32::MAX, f32::min)
}

#[test]
fn a_brushing_motion_touches_its_location_in_passing() {
    let rig = rig();
    let chest = BodyLocation {
        location: Some(BodySite::Chest),
        ..BodyLocation::default()
    };
    let w = brushing_wrist(&rig, chest);
    // Well in front of the chest, passing it on the right.
    let from = w + Vec3::new(-0.05, 0.03, 0.15);
    for (plain, brushing) in [
        (
            r#"<directedmotion direction="l"/>"#,
            r#"<directedmotion direction="l"><location_bodyarm location="chest"/></directedmotion>"#,
        ),
        (
            r#"<circularmotion axis="o"/>"#,
            r#"<circularmotion axis="o"><location_bodyarm location="chest"/></circularmotion>"#,
        ),
    ] {
        let a = Plan::from(&rig, &motion(plain), from);
        let b = Plan::from(&rig, &motion(brushing), from);
        let d = b.duration;
        assert!((a.duration - d).abs() < 1e-6);
        let pa = a.samples(0.0, d, 400);
        let pb = b.samples(0.0, d, 400);
        assert!(nearest(&pa, w) > 0.1, "{plain}: already near the chest");
        assert!(nearest(&pb, w) < 0.01, "{brushing}: {}", nearest(&pb, w));
        assert!((pa[0] - pb[0]).length() < 1e-5, "start moved");
        assert!((pa[400] - pb[400]).length() < 1e-5, "end moved");
    }
}

#[test]
fn each_repetition_of_a_growing_repetition_is_larger() {
    let rig = rig();
    let d = rig.timing.move_time();
    let ret = rig.timing.lax_return * d;
    for (change, k) in [
        ("", 1.0),
        (r#"repetition_incrdecr="increasing""#, 1.5),
        (r#"repetition_incrdecr="decreasing""#, 1.0 / 1.5),
        (
            r#"repetition_incrdecr="increasing" repetition_incrdecr_size="big""#,
            2.0,
        ),
    ] {
        let plan = Plan::new(
            &rig,
            &motion(&format!(
                r#"<rpt_motion repetition="fromstart" {change}><directedmotion direction="u"/></rpt_motion>"#
            )),
        );
        assert!((plan.duration - (2.0 * d + ret)).abs() < 1e-5);
        let first = plan.wrist(d) - plan.wrist(0.0);
        let second = plan.wrist(2.0 * d + ret) - plan.wrist(d + ret);
        assert!(
            (second.length() / first.length() - k).abs() < 1e-3,
            "{change}: {first} {second}"
        );
        assert!(second.normalize().dot(first.normalize()) > 0.999);
        // Each starts where the repetition began.
        assert!((plan.wrist(d + ret) - plan.wrist(0.0)).length() < 1e-4);
    }
    // A circle repeated from its start, larger the second time round.
    let d = rig.timing.circle_time(None);
    let plan = Plan::new(
        &rig,
        &motion(
            r#"<rpt_motion repetition="fromstart" repetition_incrdecr="increasing"><circularmotion axis="o"/></rpt_motion>"#,
        ),
    );
    assert!(
        (plan.duration - 2.0 * d).abs() < 1e-5,
        "a circle needs no return"
    );
    let first = plan.samples(0.0, d, 200);
    let second = plan.samples(d, 2.0 * d, 200);
    let ratio = extent(&second, Vec3::X) / extent(&first, Vec3::X);
    assert!((ratio - 1.5).abs() < 1e-3, "{ratio}");
    assert!((second[0] - first[0]).length() < 1e-4 && (second[200] - first[0]).length() < 1e-4);
}

#[test]
fn a_moving_repetition_starts_each_repetition_further_on() {
    let rig = rig();
    let step = rig.space.move_size;
    // The dominant hand's right is −X.
    let right = Vec3::NEG_X;
    for (inner, d) in [
        (r#"<directedmotion direction="u"/>"#, rig.timing.move_time()),
        (
            r#"<circularmotion axis="o"/>"#,
            rig.timing.circle_time(None),
        ),
    ] {
        for (attrs, steps) in [
            (r#"repetition_baseshift="r""#, [1.0, 1.0]),
            (
                r#"repetition_baseshift="r" baseshift_size="small""#,
                [0.4, 0.4],
            ),
            (
                r#"repetition_baseshift="r" baseshift_incrdecr="increasing""#,
                [1.0, 1.5],
            ),
        ] {
            let plan = Plan::new(
                &rig,
                &motion(&format!(
                    r#"<rpt_motion repetition="fromstart_several" {attrs}>{inner}</rpt_motion>"#
                )),
            );
            // Motion, return, motion, return, motion.
            let ret = rig.timing.lax_return * d;
            assert!(
                (plan.duration - (3.0 * d + 2.0 * ret)).abs() < 1e-5,
                "{attrs}"
            );
            let starts: Vec<Vec3> = (0..3).map(|i| plan.wrist(i as f32 * (d + ret))).collect();
            for (i, k) in steps.iter().enumerate() {
                let shift = starts[i + 1] - starts[i];
                assert!(
                    (shift - right * step * *k).length() < 1e-4,
                    "{inner} {attrs}: step {i} is {shift}"
                );
            }
            // The motion itself is unchanged.
            let first = plan.wrist(0.5 * d) - starts[0];
            let last = plan.wrist(2.0 * (d + ret) + 0.5 * d) - starts[2];
            assert!((first - last).length() < 1e-4);
        }
    }
}

#[test]
fn a_halting_motion_stops_abruptly() {
    let rig = rig();
    // Where the wrist is at fractions of the motion's time, as fractions of the way.
    let progress = |xml: &str, us: &[f32]| {
        let plan = Plan::new(&rig, &motion(xml));
        let d = plan.duration;
        let (a, c) = (plan.wrist(0.0), plan.wrist(d));
        let way: Vec<f32> = us
            .iter()
            .map(|u| (plan.wrist(u * d) - a).dot(c - a) / (c - a).length_squared())
            .collect();
        (way, (c - a).length())
    };
    let us = [0.54, 0.6, 0.8];
    let (plain, len) = progress(r#"<directedmotion direction="u"/>"#, &us);
    let (halt, halt_len) = progress(r#"<directedmotion direction="u" halt="true"/>"#, &us);
    assert!((len - halt_len).abs() < 1e-5, "same way");
    assert!(
        plain[1] < 0.8,
        "a targetted move is still on its way: {plain:?}"
    );
    // There at 0.6 of the time, at full speed until then (1 − 0.9^1.6 of the way in the last
    // tenth), then still.
    assert!(
        (halt[1] - 1.0).abs() < 1e-5 && (halt[2] - 1.0).abs() < 1e-5,
        "{halt:?}"
    );
    assert!(halt[1] - halt[0] > 0.14, "{halt:?}");

    // A bouncing one rebounds from there and comes back.
    let us = [0.6, 0.8, 1.0];
    for attrs in [r#"bouncing="true""#, r#"halt="true" bouncing="true""#] {
        let (bounce, _) = progress(&format!(r#"<directedmotion direction="u" {attrs}/>"#), &us);
        assert!((bounce[0] - 1.0).abs() < 1e-5, "{attrs}: {bounce:?}");
        assert!((bounce[1] - 0.85).abs() < 1e-3, "{attrs}: {bounce:?}");
        assert!((bounce[2] - 1.0).abs() < 1e-5, "{attrs}: {bounce:?}");
    }
}

#[test]
fn a_zigzag_swings_in_its_plane_and_a_zigzag_circle_across_its_own() {
    let rig = rig();
    // Out, zigzag: side to side by default (level, as Animgen's), up and down in the
    // vertical plane.
    for (attrs, along, across) in [
        ("", Vec3::X, Vec3::Y),
        (r#"ellipse_direction="v""#, Vec3::Y, Vec3::X),
    ] {
        let plan = Plan::new(
            &rig,
            &motion(&format!(
                r#"<directedmotion direction="o" zigzag_style="zigzag" {attrs}/>"#
            )),
        );
        let ps = plan.samples(0.0, plan.duration, 400);
        assert!(extent(&ps, along) > 0.02, "{attrs}: {}", extent(&ps, along));
        assert!(
            extent(&ps, across) < 1e-4,
            "{attrs}: {}",
            extent(&ps, across)
        );
    }
    // A wavy circle facing the signer swings out and in by a third of its radius.
    let radius = 1.05 * rig.space.move_size * rig.geometry.circle_medium;
    let plan = Plan::new(
        &rig,
        &motion(r#"<circularmotion axis="o" zigzag_style="wavy"/>"#),
    );
    let ps = plan.samples(0.0, plan.duration, 400);
    let z = extent(&ps, Vec3::Z);
    assert!(
        (z - 2.0 * rig.geometry.zigzag_ratio * radius).abs() < 1e-3,
        "{z} for radius {radius}"
    );
    assert!((extent(&ps, Vec3::X) - 2.0 * radius).abs() < 1e-3);
    assert!((ps[0] - ps[400]).length() < 1e-4, "back where it began");
}

#[test]
fn signs_with_every_feature_synthesise_without_jumps() {
    let rig = rig();
    let motions = [
        r#"<circularmotion axis="o" ellipse_direction="ur" size="big" incrdecr="decreasing"/>"#,
        r#"<circularmotion axis="u" ellipse_direction="v" zigzag_style="zigzag"><location_bodyarm location="chest"/></circularmotion>"#,
        r#"<directedmotion direction="r" zigzag_style="wavy" incrdecr="increasing" incrdecr_size="big" ellipse_direction="ul"/>"#,
        r#"<directedmotion direction="l"><location_bodyarm location="chin"/></directedmotion>"#,
        r#"<rpt_motion repetition="fromstart_several" repetition_incrdecr="decreasing" repetition_baseshift="dr" baseshift_size="big" baseshift_incrdecr="increasing"><circularmotion axis="l" incrdecr="increasing"/></rpt_motion>"#,
        r#"<directedmotion direction="d" halt="true" bouncing="true"/>"#,
    ];
    for symmetry in ["", r#" lr_symm="true""#] {
        let xml = format!(
            r#"<sigml><hamgestural_sign gloss="t"><sign_manual both_hands="true"{symmetry}>
            <handconfig handshape="flat" extfidir="o" palmor="d"/>
            {}
            </sign_manual></hamgestural_sign></sigml>"#,
            motions.concat()
        );
        let parsed = signcast_sigml::parse(xml.as_bytes());
        assert!(!parsed.has_errors(), "{:?}", parsed.diagnostics);
        let manual = parsed.document.signs[0].manual.as_ref().unwrap();
        assert_eq!(manual.motions.len(), motions.len());
        let out = signcast_synth::synthesize_with(
            &parsed.document,
            &rig,
            &signcast_synth::Options::default(),
        );
        assert!(out.failures.is_empty(), "{:?}", out.failures);
        let wrist = rig.sk.arms[0].wrist;
        let ws: Vec<Vec3> = out
            .clip
            .frames(25.0)
            .map(|f| rig.sk.world(&f.pose.rotations).pos[wrist])
            .collect();
        assert!(ws.iter().all(|w| w.is_finite()));
        for (i, w) in ws.windows(2).enumerate() {
            assert!((w[1] - w[0]).length() < 0.15, "step at frame {i}");
        }
    }
}
