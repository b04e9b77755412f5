//! Nonmanual synthesis on small documents and definitions built in code: mouth pictures in
//! phoneme order and timing, signs lengthened by their nonmanuals, states held into the next
//! sign, pseudomorphs composed onto bone tracks, and warnings for what an avatar lacks.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use glam::{Quat, Vec3};
use signcast_avatar::nonmanuals::Nonmanuals;
use signcast_clip::{BoneTrack, Clip, Curve, SignSpan};
use signcast_sigml::document::{
    Document, EyebrowMovement, FacialItem, HeadMovement, MouthPicture, MouthingItem, Nonmanual,
    NoseMovement, Sign, Tier,
};
use signcast_synth::nonmanual::{NmSettings, apply_with};

const DEFS: &str = r#"<nonmanuals>
<sampa phonemes="pbmB"><morph name="mbp" amount="0.7" timing="m t - m t"/></sampa>
<sampa phonemes="a:A:"><morph name="aaa" timing="m t m m t"/></sampa>
<eye_brows sigmlName="RB"><par_morph>
  <morph name="lbru" timing="x m t m s l x"/><morph name="rbru" timing="x m t m s l x"/>
</par_morph></eye_brows>
<head_movement sigmlName="NF"><morph name="HTLF" amount="0.2" timing="x m t m s l x"/></head_movement>
</nonmanuals>"#;

// COMMON's timing: m = 0.6 × 0.27, s = 1.2 × 0.27, posture at 1.2 × 0.27.
const M: f32 = 0.162;
const S: f32 = 0.324;
const POSTURE: f32 = 0.324;

fn sign(gloss: &str, nm: Nonmanual) -> Sign {
    Sign {
        gloss: gloss.into(),
        nonmanual: nm,
        ..Sign::default()
    }
}

fn picture(sampa: &str) -> Nonmanual {
    Nonmanual {
        mouthing: Some(Tier::simultaneous(vec![MouthingItem::Picture(
            MouthPicture {
                sampa: sampa.into(),
            },
        )])),
        ..Nonmanual::default()
    }
}

fn brows() -> Nonmanual {
    Nonmanual {
        facialexpr: Some(Tier::simultaneous(vec![FacialItem::Eyebrows(
            EyebrowMovement::BothEyebrowsRaised,
        )])),
        ..Nonmanual::default()
    }
}

/// A clip of `spans` with a wrist that turns during the last sign.
fn clip(spans: &[(f32, f32)]) -> Clip {
    let end = spans.last().unwrap().1;
    let start_last = spans.last().unwrap().0;
    Clip {
        bones: vec![
            BoneTrack {
                bone: "HEAD".into(),
                rest_translation: Vec3::ZERO,
                rotation: Curve::constant(Quat::from_rotation_z(0.3)),
            },
            BoneTrack {
                bone: "RWRI".into(),
                rest_translation: Vec3::ZERO,
                rotation: Curve::new(
                    vec![start_last, end],
                    vec![Quat::IDENTITY, Quat::from_rotation_x(1.0)],
                )
                .unwrap(),
            },
        ],
        morphs: Vec::new(),
        signs: spans
            .iter()
            .enumerate()
            .map(|(i, &(start, end))| SignSpan {
                gloss: format!("s{i}"),
                start,
                end,
            })
            .collect(),
        duration: end,
    }
}

fn weight(clip: &Clip, id: &str, t: f32) -> f32 {
    clip.morphs
        .iter()
        .find(|m| &*m.morph == id)
        .unwrap()
        .weight
        .sample(t)
}

#[test]
fn mouth_picture_plays_its_phonemes_in_sequence_and_lengthens_the_sign() {
    let defs = Nonmanuals::parse(DEFS).unwrap();
    let doc = Document {
        signs: vec![sign("ma", picture("\"ma:"))],
    };
    let mut c = clip(&[(0.0, 0.6)]);
    let report = apply_with(&mut c, &doc, &defs, None, &NmSettings::default(), &[]);
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
    // Channels in order of first appearance in the definitions.
    let ids: Vec<&str> = c.morphs.iter().map(|m| &*m.morph).collect();
    assert_eq!(ids, ["mbp", "aaa", "lbru", "rbru"]);
    // m: attack ends at the posture, peak 0.7, released over m while a: attacks.
    assert!((weight(&c, "mbp", POSTURE) - 0.7).abs() < 1e-3);
    assert!(weight(&c, "mbp", POSTURE - M - 0.01).abs() < 1e-6);
    assert!(weight(&c, "aaa", POSTURE).abs() < 1e-6);
    // a: peaks one m later, sustains m, releases m.
    let a_peak = POSTURE + M;
    assert!((weight(&c, "aaa", a_peak + 0.05) - 1.0).abs() < 1e-3);
    assert!(weight(&c, "mbp", a_peak + 0.01).abs() < 1e-6);
    let end = a_peak + 2.0 * M;
    assert!(weight(&c, "aaa", end - 0.05) > 0.0);
    // The picture outlasts the manual part (0.6 s): the sign is lengthened to its end.
    assert!((c.signs[0].end - end).abs() < 1e-4, "{:?}", c.signs[0]);
    assert!((c.duration - end).abs() < 1e-4);
}

#[test]
fn lengthening_a_sign_delays_the_next_and_holds_the_hands() {
    let defs = Nonmanuals::parse(DEFS).unwrap();
    let doc = Document {
        signs: vec![sign("a", picture("ma:")), sign("b", Nonmanual::default())],
    };
    let mut c = clip(&[(0.0, 0.6), (0.6, 1.2)]);
    let before = c.bones[1].rotation.clone();
    apply_with(&mut c, &doc, &defs, None, &NmSettings::default(), &[]);
    let shift = c.signs[1].start - 0.6;
    assert!((shift - (POSTURE + 3.0 * M - 0.6)).abs() < 1e-4, "{shift}");
    assert!((c.signs[1].end - c.signs[1].start - 0.6).abs() < 1e-4);
    let w = &c.bones[1].rotation;
    for t in [0.3, 0.7, c.signs[1].start] {
        assert!(
            w.sample(t).angle_between(Quat::IDENTITY) < 1e-5,
            "held at {t}"
        );
    }
    for u in [0.2, 0.5, 1.0] {
        let t_old = 0.6 + 0.6 * u;
        let got = w.sample(t_old + shift);
        assert!(got.angle_between(before.sample(t_old)) < 1e-4, "u={u}");
    }
}

#[test]
fn held_state_releases_in_the_next_sign() {
    let defs = Nonmanuals::parse(DEFS).unwrap();
    let doc = Document {
        signs: vec![sign("a", brows()), sign("b", Nonmanual::default())],
    };
    let mut c = clip(&[(0.0, 1.0), (1.0, 2.0)]);
    apply_with(&mut c, &doc, &defs, None, &NmSettings::default(), &[]);
    assert_eq!(c.signs[1].start, 1.0, "RB fits in the manual part");
    assert!(
        (weight(&c, "lbru", 0.99) - 1.0).abs() < 1e-6,
        "x…x held to the end"
    );
    let mid = weight(&c, "lbru", 1.0 + S / 2.0);
    assert!(mid > 0.2 && mid < 0.9, "releasing over s: {mid}");
    assert!(weight(&c, "lbru", 1.0 + S + 0.01).abs() < 1e-6);
}

#[test]
fn head_codes_turn_the_head_after_its_own_rotation() {
    let defs = Nonmanuals::parse(DEFS).unwrap();
    let nm = Nonmanual {
        head: Some(Tier::simultaneous(vec![HeadMovement::TiltedForward])),
        ..Nonmanual::default()
    };
    let doc = Document {
        signs: vec![sign("nod", nm)],
    };
    let mut c = clip(&[(0.0, 1.0)]);
    apply_with(&mut c, &doc, &defs, None, &NmSettings::default(), &[]);
    // HTLF 0.2: HEAD takes 1.1 of it about its local −Y, composed after its rotation.
    let want = Quat::from_rotation_z(0.3) * Quat::from_axis_angle(Vec3::NEG_Y, 0.22);
    let got = c.bones[0].rotation.sample(0.9);
    assert!(got.angle_between(want) < 1e-4, "{got:?}");
    assert!(
        c.bones[0]
            .rotation
            .sample(0.0)
            .angle_between(Quat::from_rotation_z(0.3))
            < 1e-6
    );
    assert!(
        c.morphs.iter().all(|m| m.weight.is_constant()),
        "no mesh morph moves"
    );
}

#[test]
fn missing_morph_and_undefined_code_warn_once_and_the_rest_animates() {
    let defs = Nonmanuals::parse(DEFS).unwrap();
    let mut nm = brows();
    nm.facialexpr = Some(Tier::simultaneous(vec![
        FacialItem::Eyebrows(EyebrowMovement::BothEyebrowsRaised),
        FacialItem::Nose(NoseMovement::WrinkledNose),
    ]));
    let doc = Document {
        signs: vec![sign("a", nm), sign("b", picture("ma:"))],
    };
    let mut c = clip(&[(0.0, 1.0), (1.0, 2.0)]);
    let mesh = ["mbp", "lbru", "rbru"];
    let report = apply_with(
        &mut c,
        &doc,
        &defs,
        Some(&mesh),
        &NmSettings::default(),
        &[],
    );
    assert_eq!(report.warnings.len(), 2, "{:?}", report.warnings);
    assert!(
        report
            .warnings
            .iter()
            .any(|w| w.contains("nose WR not defined"))
    );
    let lacks: Vec<_> = report
        .warnings
        .iter()
        .filter(|w| w.contains("lacks"))
        .collect();
    assert_eq!(lacks.len(), 1);
    assert!(lacks[0].contains("aaa") && !lacks[0].contains("mbp"));
    assert!(
        (weight(&c, "lbru", 0.9) - 1.0).abs() < 1e-6,
        "brows still raised"
    );
    assert!(
        weight(&c, "mbp", 1.0 + POSTURE) > 0.6,
        "the next sign still mouths"
    );
}
