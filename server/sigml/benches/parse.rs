//! Parse (+ HNS → gestural conversion) speed over the whole reference corpus, in signs/s.
//!
//! `SIGNCAST_REFERENCE=/work/shared/reference cargo bench -p signcast-sigml --bench parse`

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "sigml"))
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    out.sort();
    out
}

/// Run `f` over all inputs repeatedly for at least `min` time; signs per second.
fn measure(
    inputs: &[(PathBuf, Vec<u8>)],
    min: Duration,
    f: impl Fn(&[u8]) -> usize,
) -> (f64, usize) {
    let start = Instant::now();
    let mut rounds = 0usize;
    let mut signs = 0usize;
    while rounds == 0 || start.elapsed() < min {
        for (_, bytes) in inputs {
            signs += f(bytes);
        }
        rounds += 1;
    }
    (signs as f64 / start.elapsed().as_secs_f64(), rounds)
}

fn main() {
    let Ok(reference) = std::env::var("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping the SiGML parse benchmark");
        return;
    };
    let reference = PathBuf::from(reference);
    let min = Duration::from_secs(2);
    for (label, dir) in [
        (
            "hns (parse + convert + typed read)",
            reference.join("corpus/hns"),
        ),
        (
            "gsigml (parse + typed read)",
            reference.join("corpus/gsigml"),
        ),
    ] {
        let inputs = files(&dir);
        let bytes: usize = inputs.iter().map(|(_, b)| b.len()).sum();
        // One pass to count what comes through.
        let (mut signs, mut errors) = (0, 0);
        for (_, b) in &inputs {
            let p = signcast_sigml::parse(b);
            signs += p.document.signs.len();
            errors += p.diagnostics.iter().filter(|d| d.is_error()).count();
        }
        let (typed, rounds) = measure(&inputs, min, |b| {
            let p = signcast_sigml::parse(b);
            p.document.signs.len() + p.diagnostics.iter().filter(|d| d.is_error()).count()
        });
        let (xml_only, _) = measure(&inputs, min, |b| {
            signcast_sigml::tree::parse(b, Default::default())
                .map(|r| r.children.len())
                .unwrap_or(0)
        });
        let (write, _) = measure(&inputs, min, |b| {
            let p = signcast_sigml::parse(b);
            let xml = signcast_sigml::to_gestural_xml(&p);
            std::hint::black_box(xml);
            p.document.signs.len()
        });
        println!(
            "{label}: {} files, {:.1} KiB, {signs} signs read, {errors} sign errors",
            inputs.len(),
            bytes as f64 / 1024.0
        );
        println!("  full parse:          {typed:>10.0} signs/s ({rounds} rounds)");
        println!("  XML tree only:       {xml_only:>10.0} signs/s");
        println!("  parse + write XML:   {write:>10.0} signs/s");
    }
    // A 10 MB generated document, for the robustness claim "within a second".
    let sign = std::fs::read_to_string(reference.join("corpus/gsigml/10.sigml")).unwrap();
    let body = sign
        .split_once("<sigml>")
        .and_then(|(_, rest)| rest.rsplit_once("</sigml>"))
        .map(|(b, _)| b.to_string())
        .unwrap();
    let mut big = String::from("<sigml>");
    while big.len() < 10 * 1024 * 1024 {
        big.push_str(&body);
    }
    big.push_str("</sigml>");
    let start = Instant::now();
    let p = signcast_sigml::parse(big.as_bytes());
    println!(
        "10 MiB document: {} signs in {:.0} ms",
        p.document.signs.len(),
        start.elapsed().as_secs_f64() * 1000.0
    );
    let deep = "<sigml>".to_string()
        + &"<seq_motion>".repeat(10_000)
        + &"</seq_motion>".repeat(10_000)
        + "</sigml>";
    let start = Instant::now();
    let p = signcast_sigml::parse(deep.as_bytes());
    println!(
        "10,000-deep nesting: error \"{}\" in {:.3} ms",
        p.diagnostics
            .first()
            .map(ToString::to_string)
            .unwrap_or_default(),
        start.elapsed().as_secs_f64() * 1000.0
    );
}
