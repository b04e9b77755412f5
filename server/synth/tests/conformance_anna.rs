//! Conformance against Animgen on avatar anna (needs `SIGNCAST_REFERENCE`): every corpus sign
//! animates, wrists do not jump between frames at 25 fps, and tools/cascmp.py's corpus summary
//! stays at or below the gates below.
//!
//! Gates: the targets are a median RMS fingertip error ≤ 4 cm (p90 ≤ 10 cm) and 90 % of
//! durations within ±15 %. Where synthesis does not reach a target yet, the gate is the best
//! value reached so far plus a small margin (so a regression fails), as stated per gate.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::Command;

use signcast_avatar::Avatar;
use signcast_synth::{Options, Rig, synthesize_with};

/// Median RMS fingertip error, cm: the target 4 is met (2.569 measured with the
/// wrist-speed limit on); gate = best reached + ~0.1.
const GATE_MEDIAN_CM: f64 = 2.65;
/// p90 of the RMS fingertip error, cm: the target 10 is met (6.435 measured); gate =
/// best reached + ~0.3.
const GATE_P90_CM: f64 = 6.75;
/// Share of signs whose duration is within ±15 % of Animgen's: target and gate 0.90.
const GATE_DURATION_SHARE: f64 = 0.90;
/// The limit on a wrist step between frames at 25 fps, metres: met on every sign (the
/// keying's time warp slows a wrist above 3.4 m/s): no sign may step over it.
const MAX_STEP_M: f32 = 0.15;

#[test]
fn anna_corpus_matches_animgen() {
    let Ok(reference) = std::env::var("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping the anna conformance test");
        return;
    };
    let reference = PathBuf::from(reference);
    let avatars = reference.join("avatars");
    let avatar = Avatar::load(
        &avatars.join("anna"),
        Some(&avatars.join("COMMON").join("config.xml")),
    )
    .unwrap();
    let rig = Rig::new(&avatar.asd, &avatar.config).unwrap();
    let out = std::env::temp_dir().join(format!("signcast-conformance-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();

    let mut names: Vec<PathBuf> = std::fs::read_dir(reference.join("corpus").join("gsigml"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "sigml"))
        .collect();
    names.sort();
    assert!(names.len() >= 500, "corpus has {} signs", names.len());
    let mut failures = Vec::new();
    let mut worst_step = (0.0_f32, String::new());
    let mut over_step: Vec<String> = Vec::new();
    let wrists = [rig.sk.arms[0].wrist, rig.sk.arms[1].wrist];
    for path in &names {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let parsed = signcast_sigml::parse(&std::fs::read(path).unwrap());
        let mut s = synthesize_with(&parsed.document, &rig, &Options::default());
        signcast_synth::nonmanual::apply(&mut s.clip, &parsed.document, &avatar, &s.failures);
        for f in &s.failures {
            failures.push(format!(
                "{name}: sign {} {:?}: {}",
                f.index, f.gloss, f.message
            ));
        }
        if parsed.document.signs.is_empty() {
            failures.push(format!("{name}: no signs read"));
        }
        let mut last: Option<[glam::Vec3; 2]> = None;
        let mut sign_worst = 0.0_f32;
        for frame in s.clip.frames(25.0) {
            let w = rig.sk.world(&frame.pose.rotations);
            let now = [w.pos[wrists[0]], w.pos[wrists[1]]];
            if let Some(prev) = last {
                for k in 0..2 {
                    let step = (now[k] - prev[k]).length();
                    sign_worst = sign_worst.max(step);
                    if step > worst_step.0 {
                        worst_step = (step, format!("{name} frame {}", frame.index));
                    }
                }
            }
            last = Some(now);
        }
        if sign_worst > MAX_STEP_M {
            over_step.push(format!("{name} {sign_worst:.3}"));
        }
        let file = std::fs::File::create(out.join(format!("{name}.cas.json"))).unwrap();
        let mut w = std::io::BufWriter::new(file);
        signcast_clip::cas::write(&s.clip, 25.0, &mut w).unwrap();
    }
    assert!(
        failures.is_empty(),
        "signs that did not animate:\n{}",
        failures.join("\n")
    );
    println!("signs with a wrist step over {MAX_STEP_M} m: {over_step:?}");
    assert!(
        over_step.is_empty(),
        "{} signs step over {MAX_STEP_M} m: {over_step:?}",
        over_step.len()
    );
    assert!(
        worst_step.0 <= MAX_STEP_M,
        "wrist step {:.3} m at {}",
        worst_step.0,
        worst_step.1
    );

    let tools = reference.join("..").join("tools").join("cascmp.py");
    let result = Command::new("python3")
        .arg(&tools)
        .arg("--corpus")
        .arg(reference.join("corpus").join("cas-anna"))
        .arg(&out)
        .arg("--asd")
        .arg(avatars.join("anna").join("asd.xml"))
        .arg("--json")
        .output();
    let result = match result {
        Ok(r) if r.status.success() => r,
        Ok(r) => panic!(
            "cascmp.py failed (is numpy installed?): {}",
            String::from_utf8_lossy(&r.stderr)
        ),
        Err(e) => panic!("cannot run python3 {}: {e}", tools.display()),
    };
    let json: serde_json::Value = serde_json::from_slice(&result.stdout).unwrap();
    let summary = &json["summary"];
    let median = summary["HEADLINE_median_tips_rms_cm"].as_f64().unwrap();
    let p90 = summary["p90_tips_rms_cm"].as_f64().unwrap();
    let compared = summary["compared"].as_u64().unwrap();
    println!("cascmp summary: {summary}");
    assert_eq!(
        compared as usize,
        names.len(),
        "cascmp compared {compared} of {} signs",
        names.len()
    );
    assert!(
        median <= GATE_MEDIAN_CM,
        "median RMS fingertip error {median:.2} cm > gate {GATE_MEDIAN_CM}"
    );
    assert!(
        p90 <= GATE_P90_CM,
        "p90 RMS fingertip error {p90:.2} cm > gate {GATE_P90_CM}"
    );

    // Duration share from the per-sign table.
    let table = out.with_extension("tsv");
    let status = Command::new("python3")
        .arg(&tools)
        .arg("--corpus")
        .arg(reference.join("corpus").join("cas-anna"))
        .arg(&out)
        .arg("--asd")
        .arg(avatars.join("anna").join("asd.xml"))
        .arg("--out")
        .arg(&table)
        .output()
        .unwrap();
    assert!(status.status.success());
    let text = std::fs::read_to_string(&table).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = header.iter().position(|h| *h == "dur_ratio").unwrap();
    let ratios: Vec<f64> = lines
        .filter_map(|l| l.split('\t').nth(col).and_then(|v| v.parse().ok()))
        .collect();
    let within = ratios.iter().filter(|r| (**r - 1.0).abs() <= 0.15).count() as f64
        / ratios.len().max(1) as f64;
    println!("durations within 15 %: {:.1} %", within * 100.0);
    assert!(
        within >= GATE_DURATION_SHARE,
        "only {:.1} % of durations within 15 %",
        within * 100.0
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&table);
}
