#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Conformance of the HNS → Gestural SiGML conversion with JASigning's converter, on the
//! reference corpus (`$SIGNCAST_REFERENCE/corpus/hns` against `corpus/gsigml`) and the spec's
//! worked examples (`$SIGNCAST_REFERENCE/../spec/examples`), plus the signs the converter
//! failed on (`corpus/hns-converter-failures`).
//!
//! Every sign where we differ from the converter on purpose is listed in [`JUSTIFIED`] with
//! the reason; any other difference fails the test, as does a rate below 99 %.

use signcast_sigml::hamnosys;
use signcast_sigml::tree::{self, Element};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a difference is a converter bug that we fix on purpose (sigml.md §8.2).
const PINCHOPEN: &str = "the converter silently drops the unknown tag hampinchopen (§8.2 item 1); \
                         we read it as the open pinch handshape pinch12open";
const ZIGZAG_INCRDECR: &str = "the converter writes incrdecr on directedmotion, which the DTD does \
                               not declare there (§8.2 item 6); we write zigzag_incrdecr";
const HAMUPPERARM: &str = "the converter's symbol table spells it hamUpperarm and silently drops \
                           the DTD spelling hamupperarm (§8.2 item 1); we accept both";

/// (corpus file, sign index in the document, reason)
const JUSTIFIED: &[(&str, usize, &str)] = &[
    ("april.sigml", 0, PINCHOPEN),
    ("fruit.sigml", 0, PINCHOPEN),
    ("health.sigml", 0, PINCHOPEN),
    ("olympics.sigml", 0, PINCHOPEN),
    ("truth.sigml", 0, PINCHOPEN),
    ("zero.sigml", 0, PINCHOPEN),
];

/// (example file stem, sign index, reason)
const JUSTIFIED_EXAMPLES: &[(&str, usize, &str)] = &[
    ("ex31_zigzag_wavy", 2, ZIGZAG_INCRDECR),
    ("ex47_converter_quirks", 0, HAMUPPERARM),
];

fn reference() -> Option<PathBuf> {
    match std::env::var_os("SIGNCAST_REFERENCE") {
        Some(p) => Some(PathBuf::from(p)),
        None => {
            println!("SIGNCAST_REFERENCE not set: skipping HNS conformance tests");
            None
        }
    }
}

fn read_tree(path: &Path) -> Element {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    tree::parse(&bytes, tree::Limits::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The first structural difference between `ours` and `theirs`, as (kind, detail).
fn first_difference(ours: &Element, theirs: &Element, path: &str) -> Option<(String, String)> {
    let here = format!("{path}/{}", theirs.name);
    if ours.name != theirs.name {
        return Some((
            format!("element {} instead of {}", ours.name, theirs.name),
            here,
        ));
    }
    let mut a: Vec<_> = ours.attrs.clone();
    let mut b: Vec<_> = theirs.attrs.clone();
    a.sort();
    b.sort();
    if a != b {
        let extra: Vec<_> = a.iter().filter(|x| !b.contains(x)).collect();
        let missing: Vec<_> = b.iter().filter(|x| !a.contains(x)).collect();
        let kind = format!(
            "{}: extra [{}] missing [{}]",
            theirs.name,
            extra
                .iter()
                .map(|(k, _)| k.as_str())
                .collect::<Vec<_>>()
                .join(","),
            missing
                .iter()
                .map(|(k, _)| k.as_str())
                .collect::<Vec<_>>()
                .join(",")
        );
        return Some((kind, format!("{here}: ours {extra:?} theirs {missing:?}")));
    }
    for (x, y) in ours.children.iter().zip(&theirs.children) {
        if let Some(d) = first_difference(x, y, &here) {
            return Some(d);
        }
    }
    if ours.children.len() != theirs.children.len() {
        let names = |e: &Element| {
            e.children
                .iter()
                .map(|c| c.name.as_str())
                .collect::<Vec<_>>()
                .join(",")
        };
        return Some((
            format!("{}: child count", theirs.name),
            format!("{here}: ours [{}] theirs [{}]", names(ours), names(theirs)),
        ));
    }
    if ours.text.trim() != theirs.text.trim() {
        return Some((format!("{}: text", theirs.name), here));
    }
    None
}

#[derive(Default)]
struct Tally {
    signs: usize,
    equal: usize,
    /// (file, sign index, gloss, kind, detail)
    failures: Vec<(String, usize, String, String, String)>,
}

impl Tally {
    fn compare_document(&mut self, name: &str, input: &Element, expected: &Element) {
        let mut sign_index = 0;
        let mut out_children = expected.children.iter();
        for unit in &input.children {
            let Some(theirs) = out_children.next() else {
                self.failures.push((
                    name.into(),
                    sign_index,
                    String::new(),
                    "document: fewer signs in converter output".into(),
                    String::new(),
                ));
                return;
            };
            if unit.name != "hns_sign" {
                continue;
            }
            self.signs += 1;
            let gloss = unit.attr("gloss").unwrap_or("").to_string();
            match hamnosys::convert_sign(unit) {
                Ok(ours) => match first_difference(&ours, theirs, "") {
                    None => self.equal += 1,
                    Some((kind, detail)) => {
                        self.failures
                            .push((name.into(), sign_index, gloss, kind, detail))
                    }
                },
                Err(e) => self.failures.push((
                    name.into(),
                    sign_index,
                    gloss,
                    format!("error: {}", e.message.split(", found").next().unwrap_or("")),
                    e.to_string(),
                )),
            }
            sign_index += 1;
        }
    }

    fn report(&self, what: &str) {
        let rate = 100.0 * self.equal as f64 / self.signs.max(1) as f64;
        println!(
            "{what}: {}/{} signs structurally equal ({rate:.2} %)",
            self.equal, self.signs
        );
        let mut hist: BTreeMap<&str, usize> = BTreeMap::new();
        for f in &self.failures {
            *hist.entry(f.3.as_str()).or_default() += 1;
        }
        let mut hist: Vec<_> = hist.into_iter().collect();
        hist.sort_by_key(|h| std::cmp::Reverse(h.1));
        for (kind, n) in hist {
            println!("  {n:4}  {kind}");
        }
        for (file, i, gloss, kind, detail) in &self.failures {
            println!("  {file} sign {i} \"{gloss}\": {kind} @ {detail}");
        }
    }

    fn rate(&self) -> f64 {
        self.equal as f64 / self.signs.max(1) as f64
    }

    /// Failures not justified by `list`, and justifications that no longer match a failure.
    fn unjustified(&self, list: &[(&str, usize, &str)]) -> (Vec<String>, Vec<String>) {
        let unexpected = self
            .failures
            .iter()
            .filter(|f| !list.iter().any(|(n, i, _)| *n == f.0 && *i == f.1))
            .map(|f| format!("{} sign {} \"{}\": {}", f.0, f.1, f.2, f.4))
            .collect();
        let stale = list
            .iter()
            .filter(|(n, i, _)| !self.failures.iter().any(|f| f.0 == *n && f.1 == *i))
            .map(|(n, i, r)| format!("{n} sign {i}: {r}"))
            .collect();
        (unexpected, stale)
    }
}

#[test]
fn corpus_matches_the_reference_converter() {
    let Some(root) = reference() else { return };
    let hns = root.join("corpus/hns");
    let gsigml = root.join("corpus/gsigml");
    let mut files: Vec<_> = std::fs::read_dir(&hns)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "sigml"))
        .collect();
    files.sort();
    let mut tally = Tally::default();
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let out = gsigml.join(&name);
        if !out.exists() {
            continue;
        }
        tally.compare_document(&name, &read_tree(path), &read_tree(&out));
    }
    tally.report("corpus");
    println!("justified differences (converter bugs fixed on purpose):");
    for (file, i, why) in JUSTIFIED {
        println!("  {file} sign {i}: {why}");
    }
    assert!(tally.signs > 500, "only {} signs found", tally.signs);
    let (unexpected, stale) = tally.unjustified(JUSTIFIED);
    assert!(
        unexpected.is_empty(),
        "differences not in the justified list:\n{}",
        unexpected.join("\n")
    );
    assert!(
        stale.is_empty(),
        "justified differences that no longer occur:\n{}",
        stale.join("\n")
    );
    assert!(
        tally.rate() >= 0.99,
        "conformance {:.4} below 99 %",
        tally.rate()
    );
}

#[test]
fn spec_examples_match_the_reference_converter() {
    let Some(root) = reference() else { return };
    let dir = std::env::var_os("SIGNCAST_SPEC")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("../spec"))
        .join("examples");
    if !dir.exists() {
        println!("spec examples not found at {}: skipping", dir.display());
        return;
    }
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".hns.sigml"))
        .collect();
    files.sort();
    let mut tally = Tally::default();
    for path in &files {
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        let stem = file.trim_end_matches(".hns.sigml");
        let out = dir.join(format!("{stem}.g.sigml"));
        tally.compare_document(stem, &read_tree(path), &read_tree(&out));
    }
    tally.report("spec examples");
    assert!(tally.signs > 100);
    let (unexpected, stale) = tally.unjustified(JUSTIFIED_EXAMPLES);
    assert!(
        unexpected.is_empty(),
        "differences not in the justified list:\n{}",
        unexpected.join("\n")
    );
    assert!(
        stale.is_empty(),
        "justified differences that no longer occur:\n{}",
        stale.join("\n")
    );
}

/// Signs the converter rejected: those whose only problem is `hampinchopen` now convert; the
/// others are invalid HamNoSys and get an error naming the token and what was expected.
#[test]
fn converter_failures_convert_or_fail_with_a_position() {
    let Some(root) = reference() else { return };
    let dir = root.join("corpus/hns-converter-failures");
    let table = std::fs::read_to_string(root.join("corpus/converter_failures.tsv")).unwrap();
    let mut pinch_only = 0;
    let mut rejected = 0;
    let mut converted_other = 0;
    for line in table.lines().skip(1) {
        let cols: Vec<&str> = line.split('\t').collect();
        let (Some(name), Some(unknown), Some(note)) = (cols.first(), cols.get(10), cols.get(11))
        else {
            continue;
        };
        let path = dir.join(name);
        if !path.exists() {
            continue;
        }
        let doc = read_tree(&path);
        for (i, sign) in doc
            .children
            .iter()
            .filter(|c| c.name == "hns_sign")
            .enumerate()
        {
            let gloss = sign.attr("gloss").unwrap_or("");
            let uses_pinch = sign
                .children
                .iter()
                .flat_map(|c| &c.children)
                .any(|t| t.name == "hampinchopen");
            match hamnosys::convert_sign(sign) {
                Ok(out) => {
                    if uses_pinch {
                        pinch_only += 1;
                        let xml = out.to_xml();
                        assert!(xml.contains("pinch12open"), "{name} sign {i}: {xml}");
                    } else {
                        converted_other += 1;
                        println!("{name} sign {i} \"{gloss}\" converts (converter: {note})");
                    }
                }
                Err(e) => {
                    rejected += 1;
                    println!("{name} sign {i} \"{gloss}\": {e}");
                    // The error names a token of the sign, with its source line, and what
                    // the grammar expected there.
                    let tokens = sign
                        .children
                        .iter()
                        .find(|c| c.name == "hamnosys_manual")
                        .map_or(0, |m| m.children.len());
                    assert!(e.token_index <= tokens, "{name}: {e}");
                    assert!(e.pos.is_some_and(|p| p.line > 1), "{name}: {e:?}");
                    assert!(
                        !e.expected.is_empty() && e.message.contains("expected"),
                        "{name}: {e}"
                    );
                    assert!(
                        unknown.is_empty() || !uses_pinch || !note.contains("only"),
                        "{name}: pinch-only sign rejected: {e}"
                    );
                }
            }
        }
    }
    println!(
        "converter failures: {pinch_only} hampinchopen signs convert, {converted_other} other signs \
         convert, {rejected} rejected with a position"
    );
    assert!(
        pinch_only >= 20,
        "only {pinch_only} hampinchopen signs convert"
    );
}
