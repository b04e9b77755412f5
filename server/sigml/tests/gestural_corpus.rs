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

/// Every HNS corpus sign converts, and the typed reader keeps everything the converter wrote:
/// writing the typed sign gives back the converted tree.
#[test]
fn corpus_hns_conversions_read_without_loss() {
    let Ok(reference) = std::env::var("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping the HNS corpus typed read");
        return;
    };
    let dir = PathBuf::from(reference).join("corpus/hns");
    let files = sigml_files(&dir);
    let (mut signs, mut failures) = (0, Vec::new());
    for f in &files {
        let root = tree::parse(&std::fs::read(f).unwrap(), tree::Limits::default()).unwrap();
        for (i, el) in root.children.iter().enumerate() {
            // Mixed documents (cwa/simplestHGH) also hold gestural signs: read them as they are.
            if el.name == "hamgestural_sign" {
                match gestural::read_sign(el, i) {
                    Ok(_) => signs += 1,
                    Err(e) => failures.push(format!("{} sign {i}: read: {e}", f.display())),
                }
                continue;
            }
            let converted = match signcast_sigml::hamnosys::convert_sign(el) {
                Ok(c) => c,
                Err(e) => {
                    failures.push(format!("{} sign {i}: convert: {e}", f.display()));
                    continue;
                }
            };
            match gestural::read_sign(&converted, i) {
                Ok(sign) if gestural::write_sign(&sign).same_structure(&converted) => signs += 1,
                Ok(sign) => failures.push(format!(
                    "{} sign {i}: typed write differs:\n{}---\n{}",
                    f.display(),
                    converted.to_xml(),
                    gestural::write_sign(&sign).to_xml()
                )),
                Err(e) => failures.push(format!("{} sign {i}: read: {e}", f.display())),
            }
        }
    }
    println!(
        "{}: {signs} converted signs read and written back unchanged, {} failures",
        dir.display(),
        failures.len()
    );
    assert!(files.len() > 500);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every attribute value of every manual and non-manual element in the schema generated
/// from the DTDs (spec/gsigml_schema.json) is read, and written back unchanged (except
/// `false` flags, which mean the same as absent, and long non-manual codes, written as
/// their short code).
#[test]
fn every_schema_attribute_value_is_read_and_written() {
    let Ok(reference) = std::env::var("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping the schema coverage check");
        return;
    };
    let path = PathBuf::from(reference).join("../spec/gsigml_schema.json");
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let elements = schema["elements"].as_object().unwrap();
    let (mut checked, mut failures) = (0, Vec::new());
    for (name, def) in elements {
        let module = def["module"].as_str().unwrap_or_default();
        if module != "manual" && module != "nonmanual" {
            continue;
        }
        let attrs = def["attributes"].as_object().cloned().unwrap_or_default();
        let mut cases: Vec<(String, String)> = vec![];
        for (attr, a) in &attrs {
            let values: Vec<String> = match a["values"].as_array() {
                Some(vs) => vs.iter().map(|v| v.as_str().unwrap().to_string()).collect(),
                None if a["type"] == "boolean" => vec!["true".into(), "false".into()],
                None => sample_values(name, attr)
                    .unwrap_or_else(|| panic!("no sample value for {name}/@{attr}"))
                    .iter()
                    .map(|v| v.to_string())
                    .collect(),
            };
            cases.extend(values.into_iter().map(|v| (attr.clone(), v)));
        }
        // The element on its own too (no optional attribute).
        cases.push((String::new(), String::new()));
        for (attr, value) in cases {
            let mut el = minimal(name);
            if !attr.is_empty() {
                el.set_attr(&attr, value.as_str());
            }
            let sign = in_sign(el);
            checked += 1;
            match gestural::read_sign(&sign, 0) {
                Err(e) => failures.push(format!("{name} {attr}={value:?}: {e}")),
                Ok(typed) => {
                    let written = gestural::write_sign(&typed);
                    let dropped = value == "false" || value.contains('_') && module == "nonmanual";
                    if !dropped && !written.same_structure(&sign) {
                        failures.push(format!(
                            "{name} {attr}={value:?} not written back:\n{}",
                            written.to_xml()
                        ));
                    }
                }
            }
        }
    }
    println!("schema coverage: {checked} element/attribute values checked");
    assert!(checked > 700, "{checked}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Values for attributes whose schema type is free text with a format.
fn sample_values(element: &str, attr: &str) -> Option<&'static [&'static str]> {
    Some(match attr {
        "mainbend" | "second_mainbend" | "bend1" | "bend2" | "bend3" | "bend4" | "bend5" => &[
            "bent",
            "round",
            "hooked",
            "dblbent",
            "dblhooked",
            "halfbent",
            "012",
            "440",
        ],
        "thumbpos" | "second_thumbpos" => &["out", "halfout", "across", "opposed", "24", "00"],
        "specialfingers" => &["3", "25", "2345"],
        "exempteddigits" | "digits" | "second_digits" => &["1", "23", "12345"],
        "contactpair" | "second_contactpair" => &["23", "12"],
        "thumbbetween" => &["34"],
        "opposedfinger" => &["2", "5"],
        "duration" | "speed" | "timescale" => &["0.5", "2", "1.25"],
        "picture" if element == "mouth_picture" => &["hVlU", "skQtl@nd"],
        "movement" if element == "extra_movement" => &["X05", "OAQ"],
        _ => return None,
    })
}

/// The smallest valid instance of `name`: required attributes and children.
fn minimal(name: &str) -> tree::Element {
    use tree::Element as E;
    let motion = || E::new("nomotion");
    let hand = || E::new("handconfig");
    let item = |n: &str| match n {
        "shoulder_par" => E::new("shoulder_movement").with_attr("movement", "UL"),
        "body_par" => E::new("body_movement").with_attr("movement", "RL"),
        "head_par" => E::new("head_movement").with_attr("movement", "NO"),
        "eye_par" => E::new("eye_gaze").with_attr("direction", "UP"),
        "facial_expr_par" => E::new("nose").with_attr("movement", "WR"),
        "mouthing_par" => E::new("mouth_gesture").with_attr("movement", "L01"),
        _ => E::new("extra_movement").with_attr("movement", "X01"),
    };
    match name {
        "split_handconfig" => E::new(name).with_child(hand()).with_child(hand()),
        "split_location" => E::new(name)
            .with_child(E::new("location_bodyarm"))
            .with_child(E::new("use_locname").with_attr("use_locname", "1")),
        "use_locname" => E::new(name).with_attr("use_locname", "2"),
        "split_motion" | "par_motion" | "seq_motion" => {
            E::new(name).with_child(motion()).with_child(motion())
        }
        "tgt_motion" | "rpt_motion" => E::new(name).with_child(motion()),
        "nonman_motion" | "nonmanualconfig" => E::new(name).with_child(hand()).with_child(motion()),
        "directedmotion" => E::new(name).with_attr("direction", "u"),
        "circularmotion" => E::new(name).with_attr("axis", "o"),
        "wristmotion" => E::new(name).with_attr("motion", "nodding"),
        "crossmotion" => E::new(name).with_attr("cross", "x"),
        "shoulder_movement" => E::new(name).with_attr("movement", "UB"),
        "body_movement" => E::new(name).with_attr("movement", "TF"),
        "head_movement" => E::new(name).with_attr("movement", "SH"),
        "eye_gaze" => E::new(name).with_attr("direction", "AD"),
        "eye_brows" => E::new(name).with_attr("movement", "RB"),
        "eye_lids" => E::new(name).with_attr("movement", "CB"),
        "nose" => E::new(name).with_attr("movement", "TW"),
        "mouth_gesture" => E::new(name).with_attr("movement", "C01"),
        "mouth_picture" => E::new(name).with_attr("picture", "ha_U"),
        "mouth_meta" => E::new(name).with_attr("mouthmetatype", "holdprevious"),
        "extra_movement" => E::new(name).with_attr("movement", "X02"),
        n if n.ends_with("_par") => E::new(n).with_child(item(n)).with_child(item(n)),
        n if n.ends_with("_tier") => {
            let first = match n {
                "shoulder_tier" => item("shoulder_par"),
                "body_tier" => item("body_par"),
                "head_tier" => item("head_par"),
                "eyegaze_tier" => item("eye_par"),
                "facialexpr_tier" => item("facial_expr_par"),
                "mouthing_tier" => item("mouthing_par"),
                _ => item("extra_par"),
            };
            E::new(n).with_child(first)
        }
        n => E::new(n),
    }
}

/// Wrap an element in the smallest sign that can hold it.
fn in_sign(el: tree::Element) -> tree::Element {
    use tree::Element as E;
    let sign = E::new("hamgestural_sign").with_attr("gloss", "schema");
    let tier_of = |item: &str| -> Option<&'static str> {
        Some(match item {
            "shoulder_movement" | "shoulder_par" => "shoulder_tier",
            "body_movement" | "body_par" => "body_tier",
            "head_movement" | "head_par" => "head_tier",
            "eye_gaze" | "eye_par" => "eyegaze_tier",
            "eye_brows" | "eye_lids" | "nose" | "facial_expr_par" => "facialexpr_tier",
            "mouth_gesture" | "mouth_picture" | "mouth_meta" | "mouthing_par" => "mouthing_tier",
            "extra_movement" | "extra_par" => "extra_tier",
            _ => return None,
        })
    };
    match el.name.as_str() {
        "sign_manual" => sign.with_child(el),
        "sign_nonmanual" => sign.with_child(el.with_child(minimal("head_tier"))),
        n if n.ends_with("_tier") => sign.with_child(E::new("sign_nonmanual").with_child(el)),
        "neutral" => sign.with_child(
            E::new("sign_nonmanual").with_child(
                minimal("head_tier")
                    .with_child(el)
                    .with_child(minimal("head_movement")),
            ),
        ),
        n => match tier_of(n) {
            Some(tier) => {
                sign.with_child(E::new("sign_nonmanual").with_child(E::new(tier).with_child(el)))
            }
            None if n == "changeposture" => sign
                .with_child(E::new("sign_manual").with_child(E::new("tgt_motion").with_child(el))),
            None => sign.with_child(E::new("sign_manual").with_child(el)),
        },
    }
}
