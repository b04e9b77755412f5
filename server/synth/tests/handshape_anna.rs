//! Handshapes against Animgen on avatar anna: for every corpus sign with one static
//! handshape, our finger and thumb joint rotations against Animgen's at the frame of the sign
//! where its fingers are stillest. Needs `SIGNCAST_REFERENCE` (the JASigning reference
//! folder) and `gzip` on the PATH.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::Quat;
use signcast_avatar::asd::Asd;
use signcast_avatar::config::Config;
use signcast_clip::cas::{self, CasSign};
use signcast_sigml::document::{HandConfig, HandConfigItem, Manual, Motion, MotionKind};
use signcast_synth::handshape::{Hands, Side, bone_names, overlay};

/// Median over signs of the RMS joint error (degrees) must stay below this. Measured: 0.42°.
const MEDIAN_RMS_BOUND_DEG: f64 = 1.0;
/// 90th percentile bound (measured 0.47°).
const P90_RMS_BOUND_DEG: f64 = 2.0;

fn has_shape(c: &HandConfig) -> bool {
    c.handshape.is_some()
        || c.second_handshape.is_some()
        || c.mainbend.is_some()
        || c.thumbpos.is_some()
        || c.ceeopening.is_some()
        || c.bend.iter().any(Option::is_some)
        || c.splay.is_some()
}

fn item_has_shape(i: &HandConfigItem) -> bool {
    match i {
        HandConfigItem::Both(c) => has_shape(c),
        HandConfigItem::Split {
            dominant,
            nondominant,
        } => has_shape(dominant) || has_shape(nondominant),
    }
}

/// Whether a motion changes the handshape (posture change or finger play).
fn changes_shape(m: &Motion) -> bool {
    match &m.kind {
        MotionKind::Fingerplay { .. } => true,
        MotionKind::Target {
            motion,
            hand_configs,
            ..
        } => hand_configs.iter().any(item_has_shape) || changes_shape(motion),
        MotionKind::Par(v) | MotionKind::Seq(v) => v.iter().any(changes_shape),
        MotionKind::Split {
            dominant,
            nondominant,
        } => changes_shape(dominant) || changes_shape(nondominant),
        MotionKind::Repeat { motion, .. } => changes_shape(motion),
        _ => false,
    }
}

/// The static hand configurations of a simple sign: (dominant, non-dominant if both hands
/// copy it).
fn static_shape(manual: &Manual) -> Option<(HandConfig, Option<HandConfig>)> {
    if !manual.compound.is_empty()
        || manual.hands.nondominant
        || manual.motions.iter().any(changes_shape)
    {
        return None;
    }
    let mut dom = HandConfig::default();
    let mut split = false;
    for item in &manual.hand_configs {
        match item {
            HandConfigItem::Both(c) => dom = overlay(&dom, c),
            HandConfigItem::Split { dominant, .. } => {
                if has_shape(dominant) {
                    split = true;
                }
                dom = overlay(&dom, dominant);
            }
        }
    }
    dom.handshape?;
    let both = manual.hands.both_hands && !split;
    Some((dom.clone(), both.then_some(dom)))
}

fn gunzip(path: &Path) -> String {
    let out = Command::new("gzip")
        .arg("-dc")
        .arg(path)
        .output()
        .expect("run gzip");
    assert!(out.status.success(), "gzip -dc {}", path.display());
    String::from_utf8(out.stdout).unwrap()
}

/// Animgen's rotations of `names` at the stillest frame (least summed joint motion since the
/// previous frame) in 30–85 % of the sign, if the fingers are still there (< 0.5° summed).
fn settled(sign: &CasSign, names: &[&str; 19]) -> Option<Vec<Quat>> {
    let frames: Vec<Vec<Quat>> = sign
        .frames
        .iter()
        .map(|f| {
            names
                .iter()
                .map(|n| {
                    let b = f.bones.iter().find(|b| b.id4cc == *n).expect("bone in CAS");
                    let r = b.rot;
                    Quat::from_xyzw(r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32).normalize()
                })
                .collect()
        })
        .collect();
    let n = frames.len();
    let lo = ((n as f32 * 0.3) as usize).max(1);
    let hi = ((n as f32 * 0.85) as usize).max(lo + 1).min(n);
    let mut best: Option<(f32, usize)> = None;
    for k in lo..hi {
        let d: f32 = frames[k]
            .iter()
            .zip(&frames[k - 1])
            .map(|(a, b)| a.angle_between(*b).to_degrees())
            .sum();
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, k));
        }
    }
    let (d, k) = best?;
    (d < 0.5).then(|| frames[k].clone())
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

#[test]
fn static_handshapes_match_animgen_on_anna() {
    let Some(reference) = std::env::var_os("SIGNCAST_REFERENCE").map(PathBuf::from) else {
        println!("SIGNCAST_REFERENCE not set: skipping handshapes against Animgen");
        return;
    };
    let anna = reference.join("avatars/anna");
    let asd = Asd::parse(&std::fs::read_to_string(anna.join("asd.xml")).unwrap()).unwrap();
    let config = Config::parse(
        &std::fs::read_to_string(anna.join("config.xml")).unwrap(),
        &std::fs::read_to_string(reference.join("avatars/COMMON/config.xml")).unwrap(),
    )
    .unwrap();
    let hands = Hands::new(&config.hands, &asd, config.wait_gesture()).unwrap();

    let mut entries: Vec<PathBuf> = std::fs::read_dir(reference.join("corpus/gsigml"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    let mut per_sign: Vec<(f64, String)> = Vec::new();
    let mut all_joints: Vec<f64> = Vec::new();
    let mut failures = Vec::new();
    for path in entries {
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let cas_path = reference.join(format!("corpus/cas-anna/{stem}.cas.json.gz"));
        if !cas_path.exists() {
            continue;
        }
        let parsed = signcast_sigml::parse(&std::fs::read(&path).unwrap());
        // One sign per file keeps CAS and document signs aligned without guessing.
        if parsed.document.signs.len() != 1 || parsed.has_errors() {
            continue;
        }
        let Some(manual) = parsed.document.signs[0].manual.as_ref() else {
            continue;
        };
        let Some((dom, nondom)) = static_shape(manual) else {
            continue;
        };
        let cas = cas::from_json(&gunzip(&cas_path)).unwrap();
        let Some(sign) = cas.first() else { continue };
        for (side, cfg) in [(Side::Right, Some(dom)), (Side::Left, nondom)] {
            let Some(cfg) = cfg else { continue };
            let names = bone_names(side);
            let Some(theirs) = settled(sign, &names) else {
                continue;
            };
            let ours = match hands.hand_pose(&cfg, side) {
                Ok(p) => p,
                Err(e) => {
                    failures.push(format!("{stem}: {e}"));
                    continue;
                }
            };
            let errs: Vec<f64> = ours
                .rotations
                .iter()
                .zip(&theirs)
                .map(|(a, b)| f64::from(a.angle_between(*b).to_degrees()))
                .collect();
            let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
            all_joints.extend(&errs);
            per_sign.push((rms, format!("{stem}/{:?}", side)));
        }
    }
    assert!(
        failures.is_empty(),
        "handshapes that could not be made: {failures:?}"
    );
    assert!(
        per_sign.len() >= 300,
        "only {} static signs compared",
        per_sign.len()
    );
    let mut rms: Vec<f64> = per_sign.iter().map(|(r, _)| *r).collect();
    rms.sort_by(f64::total_cmp);
    all_joints.sort_by(f64::total_cmp);
    let median = percentile(&rms, 0.5);
    let p90 = percentile(&rms, 0.9);
    per_sign.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!(
        "finger rotation error vs Animgen (anna, {} hands of static signs): median per-sign RMS {median:.2}°, p90 {p90:.2}°, max {:.2}° ({}), median joint {:.2}°, p99 joint {:.2}°",
        per_sign.len(),
        per_sign[0].0,
        per_sign[0].1,
        percentile(&all_joints, 0.5),
        percentile(&all_joints, 0.99),
    );
    assert!(
        median <= MEDIAN_RMS_BOUND_DEG,
        "median per-sign RMS {median:.2}° > {MEDIAN_RMS_BOUND_DEG}°"
    );
    assert!(
        p90 <= P90_RMS_BOUND_DEG,
        "p90 per-sign RMS {p90:.2}° > {P90_RMS_BOUND_DEG}°"
    );
}

#[test]
fn rest_hand_is_animgens_first_frame() {
    let Some(reference) = std::env::var_os("SIGNCAST_REFERENCE").map(PathBuf::from) else {
        println!("SIGNCAST_REFERENCE not set: skipping the rest hand against Animgen");
        return;
    };
    let anna = reference.join("avatars/anna");
    let asd = Asd::parse(&std::fs::read_to_string(anna.join("asd.xml")).unwrap()).unwrap();
    let config = Config::parse(
        &std::fs::read_to_string(anna.join("config.xml")).unwrap(),
        &std::fs::read_to_string(reference.join("avatars/COMMON/config.xml")).unwrap(),
    )
    .unwrap();
    let hands = Hands::new(&config.hands, &asd, config.wait_gesture()).unwrap();
    // Frame 0 of every Animgen output is the wait posture (avatar-files.md §2.2.14).
    let cas = cas::from_json(&gunzip(
        &reference.join("corpus/cas-anna/about.cas.json.gz"),
    ))
    .unwrap();
    let frame = &cas[0].frames[0];
    for side in [Side::Right, Side::Left] {
        let ours = hands.rest_pose(side);
        let mut worst = 0.0f32;
        for (name, q) in bone_names(side).iter().zip(&ours.rotations) {
            let r = frame.bones.iter().find(|b| b.id4cc == *name).unwrap().rot;
            let theirs =
                Quat::from_xyzw(r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32).normalize();
            worst = worst.max(q.angle_between(theirs).to_degrees());
        }
        println!("rest hand {side:?}: worst joint {worst:.2}° from Animgen's frame 0");
        assert!(worst < 2.0, "{side:?} rest hand {worst:.2}° off");
    }
}

/// Every reference avatar gets hands, and every base form with every thumb position makes
/// finite rotations on both hands.
#[test]
fn every_reference_avatar_makes_every_base_form() {
    use signcast_sigml::document::{Handshape, ThumbName, ThumbPos};
    let Some(reference) = std::env::var_os("SIGNCAST_REFERENCE").map(PathBuf::from) else {
        println!("SIGNCAST_REFERENCE not set: skipping handshapes on every avatar");
        return;
    };
    let common = std::fs::read_to_string(reference.join("avatars/COMMON/config.xml")).unwrap();
    let mut count = 0;
    for entry in std::fs::read_dir(reference.join("avatars")).unwrap() {
        let dir = entry.unwrap().path();
        if !dir.join("asd.xml").exists() {
            continue;
        }
        let asd = Asd::parse(&std::fs::read_to_string(dir.join("asd.xml")).unwrap()).unwrap();
        let config = Config::parse(
            &std::fs::read_to_string(dir.join("config.xml")).unwrap(),
            &common,
        )
        .unwrap();
        let hands = Hands::new(&config.hands, &asd, config.wait_gesture())
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        // Flat: the proximal phalanges point along the wrist's bone axis; fist: they point into
        // the palm (+Y for the right hand, −Y for the left) and the middle ones back.
        let flat = HandConfig {
            handshape: Some(Handshape::Flat),
            ..HandConfig::default()
        };
        let fist = HandConfig {
            handshape: Some(Handshape::Fist),
            ..HandConfig::default()
        };
        for side in [Side::Right, Side::Left] {
            let idx = hands.bone_indices(side);
            let (pf, pk) = (
                hands.hand_pose(&flat, side).unwrap(),
                hands.hand_pose(&fist, side).unwrap(),
            );
            let palm = if side == Side::Right { 1.0 } else { -1.0 };
            for k in 0..4 {
                let mc = idx[3 + 4 * k].map_or(Quat::IDENTITY, |i| asd.joints[i].rotation);
                let base = |p: &signcast_synth::handshape::HandPose| mc * p.rotations[4 + 4 * k];
                let d_flat = base(&pf) * glam::Vec3::X;
                assert!(
                    d_flat.x > 0.85,
                    "{}: {side:?} finger {k} flat points {d_flat}",
                    dir.display()
                );
                let d_base = base(&pk) * glam::Vec3::X;
                assert!(
                    d_base.y * palm > 0.7,
                    "{}: {side:?} finger {k} fist proximal phalanx {d_base}",
                    dir.display()
                );
                let d_mid = base(&pk) * pk.rotations[5 + 4 * k] * glam::Vec3::X;
                assert!(
                    d_mid.x < -0.5,
                    "{}: {side:?} finger {k} fist middle phalanx {d_mid}",
                    dir.display()
                );
            }
        }
        for &h in Handshape::ALL {
            for t in [
                None,
                Some(ThumbName::Out),
                Some(ThumbName::Across),
                Some(ThumbName::Opposed),
            ] {
                let cfg = HandConfig {
                    handshape: Some(h),
                    thumbpos: t.map(ThumbPos::Named),
                    ..HandConfig::default()
                };
                for side in [Side::Right, Side::Left] {
                    let pose = hands
                        .hand_pose(&cfg, side)
                        .unwrap_or_else(|e| panic!("{}: {h:?}: {e}", dir.display()));
                    assert!(
                        pose.rotations
                            .iter()
                            .all(|q| q.is_finite() && (q.length() - 1.0).abs() < 1e-3)
                    );
                }
            }
        }
        count += 1;
    }
    assert_eq!(count, 17, "expected the 17 reference avatars");
}
