//! Every real Gestural SiGML file of the reference corpus reads into the typed Document and
//! writes back to a structurally equal tree (same elements in order, same attribute
//! name/value sets). Needs `SIGNCAST_REFERENCE`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use signcast_sigml::{gestural, tree};

fn sigml_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "sigml"))
        .collect();
    files.sort();
    files
}

/// Parse, read typed, write, compare. `Err` says why not.
fn round_trip(path: &Path) -> Result<usize, String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let root = tree::parse(&bytes, tree::Limits::default()).map_err(|e| format!("XML: {e}"))?;
    let doc = gestural::from_tree(&root).map_err(|e| format!("read: {e}"))?;
    let written = gestural::to_tree(&doc);
    if !root.same_structure(&written) {
        // Name the first differing sign to make the failure actionable.
        for (i, (a, b)) in root.children.iter().zip(&written.children).enumerate() {
            if !a.same_structure(b) {
                return Err(format!(
                    "sign {i} differs:\n--- read\n{}--- written\n{}",
                    a.to_xml(),
                    b.to_xml()
                ));
            }
        }
        return Err("different number of signs".into());
    }
    // Reading what we wrote gives the same document again.
    let again = gestural::from_tree(
        &tree::parse_str(&gestural::to_xml(&doc), tree::Limits::default())
            .map_err(|e| e.to_string())?,
    )
    .map_err(|e| format!("re-read: {e}"))?;
    let strip = |d: &signcast_sigml::Document| {
        let mut d = d.clone();
        for s in &mut d.signs {
            s.source = Default::default();
        }
        d
    };
    if strip(&again) != strip(&doc) {
        return Err("typed document changed after write + re-read".into());
    }
    Ok(doc.signs.len())
}

fn check_dir(dir: &Path) -> (usize, usize, Vec<String>) {
    let files = sigml_files(dir);
    let mut signs = 0;
    let mut failures = Vec::new();
    for f in &files {
        match round_trip(f) {
            Ok(n) => signs += n,
            Err(e) => failures.push(format!("{}: {e}", f.display())),
        }
    }
    let passed = files.len() - failures.len();
    println!(
        "{}: {passed}/{} files round-trip ({:.1} %), {signs} signs",
        dir.display(),
        files.len(),
        100.0 * passed as f64 / files.len().max(1) as f64
    );
    for f in &failures {
        println!("FAIL {f}");
    }
    (passed, files.len(), failures)
}

#[test]
fn corpus_gestural_sigml_round_trips() {
    let Ok(reference) = std::env::var("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping the Gestural SiGML corpus round trip");
        return;
    };
    let reference = PathBuf::from(reference);
    let mut all_failures = Vec::new();
    let mut total = 0;
    for dir in [
        reference.join("corpus/gsigml"),
        reference.join("corpus-nm/gsigml"),
    ] {
        let (_, n, failures) = check_dir(&dir);
        assert!(n > 0, "no .sigml files in {}", dir.display());
        total += n;
        all_failures.extend(failures);
    }
    // The converter's outputs for the spec's examples (spec/ sits next to reference/).
    let examples = reference.join("../spec/examples");
    if examples.is_dir() {
        let files: Vec<PathBuf> = sigml_files(&examples)
            .into_iter()
            .filter(|p| p.to_string_lossy().ends_with(".g.sigml"))
            .collect();
        for f in &files {
            if let Err(e) = round_trip(f) {
                all_failures.push(format!("{}: {e}", f.display()));
            }
        }
        println!("spec examples: {} .g.sigml files", files.len());
        total += files.len();
    }
    assert!(
        all_failures.is_empty(),
        "{} of {total} files do not round-trip:\n{}",
        all_failures.len(),
        all_failures.join("\n")
    );
}
