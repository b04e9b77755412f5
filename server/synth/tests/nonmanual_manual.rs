//! The main corpus synthesized for anna with nonmanuals (`synthesize`) and without them
//! (`synthesize_with`, zero morphs), both compared with Animgen by tools/cascmp.py: the
//! nonmanuals must not make the manual part worse (fingertip error, durations), and should
//! bring the morph amounts closer. Needs `SIGNCAST_REFERENCE` and python3 with numpy.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

use signcast_avatar::Avatar;
use signcast_synth::{Options, Rig, synthesize, synthesize_with, zero_morphs};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

/// Per-sign columns of cascmp's corpus table: (tips RMS cm, duration ratio, morph RMS).
fn cascmp_table(tool: &Path, refdir: &Path, cand: &Path, asd: &Path) -> Vec<(f64, f64, f64)> {
    let table = cand.with_extension("tsv");
    let run = Command::new("python3")
        .arg(tool)
        .arg("--corpus")
        .arg(refdir)
        .arg(cand)
        .arg("--asd")
        .arg(asd)
        .arg("--out")
        .arg(&table)
        .output()
        .expect("python3 runs");
    assert!(
        run.status.success(),
        "cascmp.py: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&table).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (tips, dur, morph) = (col("tips_rms_cm"), col("dur_ratio"), col("morph_rms"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            let num = |i: usize| f.get(i).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN);
            (num(tips), num(dur), num(morph))
        })
        .collect()
}

#[test]
fn nonmanuals_keep_the_manual_part_and_improve_the_morphs() {
    let Some(reference) = std::env::var_os("SIGNCAST_REFERENCE").map(PathBuf::from) else {
        println!("SIGNCAST_REFERENCE not set: skipping manual-part check with nonmanuals");
        return;
    };
    let anna = reference.join("avatars/anna");
    let avatar = Avatar::load(&anna, None).unwrap();
    let rig = Rig::new(&avatar.asd, &avatar.config).unwrap();
    let base = std::env::temp_dir().join(format!("signcast-nm-manual-{}", std::process::id()));
    let (with_nm, without) = (base.join("with"), base.join("without"));
    std::fs::create_dir_all(&with_nm).unwrap();
    std::fs::create_dir_all(&without).unwrap();
    let mut names: Vec<PathBuf> = std::fs::read_dir(reference.join("corpus/gsigml"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "sigml"))
        .collect();
    names.sort();
    assert!(names.len() >= 500);
    for path in &names {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let doc = signcast_sigml::parse(&std::fs::read(path).unwrap()).document;
        let a = synthesize(&doc, &avatar, &Options::default()).unwrap();
        let mut b = synthesize_with(&doc, &rig, &Options::default());
        b.clip.morphs = zero_morphs(&avatar.cas_morph_ids());
        for (dir, clip) in [(&with_nm, &a.clip), (&without, &b.clip)] {
            let f = std::fs::File::create(dir.join(format!("{name}.cas.json"))).unwrap();
            signcast_clip::cas::write(clip, 25.0, &mut std::io::BufWriter::new(f)).unwrap();
        }
    }
    let tool = reference.join("../tools/cascmp.py");
    let refdir = reference.join("corpus/cas-anna");
    let asd = anna.join("asd.xml");
    let a = cascmp_table(&tool, &refdir, &with_nm, &asd);
    let b = cascmp_table(&tool, &refdir, &without, &asd);
    let stats = |t: &[(f64, f64, f64)]| {
        let within = t.iter().filter(|r| (r.1 - 1.0).abs() <= 0.15).count() as f64 / t.len() as f64;
        (
            median(t.iter().map(|r| r.0).collect()),
            within,
            median(t.iter().map(|r| r.2).collect()),
            t.iter().map(|r| r.2).sum::<f64>() / t.len() as f64,
        )
    };
    let (tips_a, dur_a, morph_a, mean_a) = stats(&a);
    let (tips_b, dur_b, morph_b, mean_b) = stats(&b);
    println!(
        "signs {}: with nonmanuals tips median {tips_a:.3} cm, durations within 15 % {:.1} %, \
         morph RMS median {morph_a:.4} mean {mean_a:.4}\n\
         without: tips median {tips_b:.3} cm, durations within 15 % {:.1} %, morph RMS median \
         {morph_b:.4} mean {mean_b:.4}",
        a.len(),
        dur_a * 100.0,
        dur_b * 100.0
    );
    assert_eq!(a.len(), names.len());
    assert!(tips_a <= tips_b + 0.1, "fingertips {tips_a} vs {tips_b}");
    assert!(dur_a >= dur_b - 0.01, "durations {dur_a} vs {dur_b}");
    assert!(mean_a < mean_b, "morphs {mean_a} vs {mean_b}");
    let _ = std::fs::remove_dir_all(&base);
}
