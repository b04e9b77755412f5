//! The nonmanual corpus (corpus-nm) synthesized for anna and compared with Animgen's frames
//! by `tools/nmcmp.py`. Needs `SIGNCAST_REFERENCE` and python3 with numpy.
//!
//! Measures, over the corpus's signs:
//! * morph: the median, over every (file, morph channel active in either clip), of the
//!   channel's RMS amount error;
//! * head / neck: the median over files of the HEAD and NEC1 RMS rotation error (degrees),
//!   over all files and over the files whose signs have a head, body or extra tier.
//!
//! Set `SIGNCAST_NM_OUT=DIR` to keep the CAS files and the per-file table.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::Command;

use signcast_avatar::Avatar;
use signcast_synth::{Options, synthesize};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

#[test]
fn corpus_nm_against_animgen() {
    let Some(reference) = std::env::var_os("SIGNCAST_REFERENCE").map(PathBuf::from) else {
        println!("SIGNCAST_REFERENCE not set: skipping the nonmanual corpus against Animgen");
        return;
    };
    let corpus = reference.join("corpus-nm");
    let tools = reference.join("../tools");
    let anna = reference.join("avatars/anna");
    let avatar = Avatar::load(&anna, None).expect("anna loads");
    let out = match std::env::var_os("SIGNCAST_NM_OUT") {
        Some(d) => PathBuf::from(d),
        None => std::env::temp_dir().join(format!("signcast-nm-{}", std::process::id())),
    };
    std::fs::create_dir_all(&out).unwrap();
    let names: Vec<String> = std::fs::read_to_string(corpus.join("visible.txt"))
        .unwrap()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect();
    assert!(names.len() > 50, "corpus list");

    let mut morph_rms = Vec::new();
    let (mut head_all, mut neck_all, mut head_moving, mut neck_moving) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut table = String::from("name\tmorphs\tworst_morph\tworst_rms\tHEAD\tNEC1\tdur_ratio\n");
    for name in &names {
        let sigml = corpus.join("gsigml").join(format!("{name}.sigml"));
        let parsed = signcast_sigml::parse(&std::fs::read(&sigml).unwrap());
        let doc = parsed.document;
        let moving = doc.signs.iter().any(|s| {
            s.nonmanual.head.is_some() || s.nonmanual.body.is_some() || s.nonmanual.extra.is_some()
        });
        let synth = synthesize(&doc, &avatar, &Options::default()).expect("synthesis");
        let cand = out.join(format!("{name}.cas.json"));
        let mut f = std::io::BufWriter::new(std::fs::File::create(&cand).unwrap());
        signcast_clip::cas::write(&synth.clip, 25.0, &mut f).unwrap();
        drop(f);
        let refp = corpus.join("cas-anna").join(format!("{name}.cas.json.gz"));
        // nmcmp.compare, printed as lines: `morph NAME RMS` and `bone NAME RMS`, `ratio R`.
        let script = "import sys; sys.path.insert(0, sys.argv[1]); import nmcmp, casfk as K\n\
sk = K.Skeleton.from_asd(sys.argv[4]); r = nmcmp.compare(sk, sys.argv[2], sys.argv[3])\n\
[print('morph', m, s['rms']) for m, s in r['morphs'].items()]\n\
[print('bone', b, s['rms']) for b, s in r['bones'].items()]\n\
print('ratio', r['duration_ratio'])";
        let run = Command::new("python3")
            .arg("-c")
            .arg(script)
            .arg(&tools)
            .arg(&refp)
            .arg(&cand)
            .arg(anna.join("asd.xml"))
            .output()
            .expect("python3 runs");
        assert!(
            run.status.success(),
            "nmcmp on {name}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let text = String::from_utf8(run.stdout).unwrap();
        let mut worst = ("-".to_string(), 0.0);
        let (mut n_morphs, mut head, mut neck, mut ratio) = (0, f64::NAN, f64::NAN, f64::NAN);
        for line in text.lines() {
            let parts: Vec<&str> = line.split_whitespace().collect();
            match parts.as_slice() {
                ["morph", m, v] => {
                    let v: f64 = v.parse().unwrap();
                    morph_rms.push(v);
                    n_morphs += 1;
                    if v > worst.1 {
                        worst = (m.to_string(), v);
                    }
                }
                ["bone", "HEAD", v] => head = v.parse().unwrap(),
                ["bone", "NEC1", v] => neck = v.parse().unwrap(),
                ["ratio", v] => ratio = v.parse().unwrap_or(f64::NAN),
                _ => {}
            }
        }
        head_all.push(head);
        neck_all.push(neck);
        if moving {
            head_moving.push(head);
            neck_moving.push(neck);
        }
        table.push_str(&format!(
            "{name}\t{}\t{}\t{:.3}\t{head:.2}\t{neck:.2}\t{:.3}\n",
            n_morphs, worst.0, worst.1, ratio
        ));
    }
    std::fs::write(out.join("nm_table.tsv"), &table).unwrap();
    let m = median(morph_rms.clone());
    let (h, n) = (median(head_all), median(neck_all));
    let (hm, nm) = (median(head_moving.clone()), median(neck_moving.clone()));
    println!("{table}");
    println!(
        "files {}  morph channels {}  median morph RMS {m:.4}\n\
         median HEAD RMS {h:.2} deg, NEC1 {n:.2} deg (all files)\n\
         median HEAD RMS {hm:.2} deg, NEC1 {nm:.2} deg ({} files with head/body/extra tiers)",
        names.len(),
        morph_rms.len(),
        head_moving.len()
    );
    // The targets: median morph RMS ≤ 0.05, head and neck ≤ 3°.
    assert!(m <= 0.05, "median morph RMS {m}");
    assert!(hm <= 3.0 && nm <= 3.0, "head {hm} neck {nm}");
    assert!(h <= 3.0 && n <= 3.0, "head {h} neck {n}");
    // Regression gates, from the values reached (0.0011, 0.03° / 0.05°) with a margin.
    assert!(m <= 0.005, "median morph RMS {m} regressed");
    assert!(hm <= 0.5 && nm <= 0.5, "head {hm} neck {nm} regressed");
}
