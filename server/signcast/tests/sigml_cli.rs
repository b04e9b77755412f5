//! `signcast sigml to-gestural` / `check`, run as the real binary.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

const GOOD_HNS: &str = r#"  <hns_sign gloss="chest">
    <hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/><hamchest/></hamnosys_manual>
  </hns_sign>
"#;
const GOOD_GESTURAL: &str = r#"  <hamgestural_sign gloss="fist">
    <sign_manual><handconfig handshape="fist" extfidir="o" palmor="d"/></sign_manual>
  </hamgestural_sign>
"#;
const BAD_GESTURAL: &str = r#"  <hamgestural_sign gloss="broken">
    <sign_manual><handconfig handshape="spoon"/></sign_manual>
  </hamgestural_sign>
"#;

fn signcast(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_signcast"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    // A run refused before it reads its input may close the pipe first (a broken pipe here
    // is not the test's failure; what the run printed and returned is).
    if let Err(e) = input.write_all(stdin.unwrap_or("").as_bytes()) {
        assert_eq!(
            e.kind(),
            std::io::ErrorKind::BrokenPipe,
            "writing stdin: {e}"
        );
    }
    drop(input);
    child.wait_with_output().unwrap()
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let path =
        std::env::temp_dir().join(format!("signcast-sigml-cli-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

#[test]
fn to_gestural_prints_converted_signs_and_reports_the_failing_one() {
    let doc = format!("<sigml>\n{GOOD_HNS}{BAD_GESTURAL}{GOOD_GESTURAL}</sigml>\n");
    let path = temp_file("mixed.sigml", &doc);
    let out = signcast(&["sigml", "to-gestural", path.to_str().unwrap()], None);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    let stderr = text(&out.stderr);
    // stdout is a Gestural SiGML document of the two good signs, in order.
    let parsed = signcast_sigml::parse(stdout.as_bytes());
    assert!(
        parsed.diagnostics.is_empty(),
        "{stdout}\n{:?}",
        parsed.diagnostics
    );
    let glosses: Vec<&str> = parsed
        .document
        .signs
        .iter()
        .map(|s| s.gloss.as_str())
        .collect();
    assert_eq!(glosses, ["chest", "fist"]);
    assert!(stdout.contains(r#"location="chest""#), "{stdout}");
    assert!(!stdout.contains("hns_sign"), "{stdout}");
    // One diagnostic line: FILE:LINE:COL: sign N "gloss": message.
    let want = format!(
        "{}:6:18: sign 2 \"broken\": <handconfig>: attribute handshape=\"spoon\"",
        path.display()
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with(&want), "{stderr}\nwanted {want}");
    std::fs::remove_file(path).unwrap();
}

#[test]
fn to_gestural_reads_standard_input_and_succeeds_on_a_valid_document() {
    let doc = format!("<sigml>\n{GOOD_HNS}{GOOD_GESTURAL}</sigml>\n");
    let out = signcast(&["sigml", "to-gestural", "-"], Some(&doc));
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    let parsed = signcast_sigml::parse(&out.stdout);
    assert_eq!(parsed.document.signs.len(), 2);
    assert!(parsed.diagnostics.is_empty());
}

#[test]
fn check_prints_only_diagnostics() {
    let good = temp_file("good.sigml", &format!("<sigml>\n{GOOD_GESTURAL}</sigml>\n"));
    let out = signcast(&["sigml", "check", good.to_str().unwrap()], None);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out.stdout.is_empty() && out.stderr.is_empty());

    let bad = format!("<sigml>\n{BAD_GESTURAL}");
    let out = signcast(&["sigml", "check", "-"], Some(&bad));
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    assert!(stderr.starts_with("<stdin>:"), "{stderr}");
    assert!(
        stderr.contains("ends inside <sigml>"),
        "malformed XML is reported: {stderr}"
    );
    std::fs::remove_file(good).unwrap();
}

#[test]
fn hamnosys_strings_convert_and_bad_ones_name_the_character() {
    let out = signcast(
        &[
            "sigml",
            "to-gestural",
            "--hamnosys",
            "\u{E001}\u{E020}\u{E03C}\u{E052}",
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let parsed = signcast_sigml::parse(&out.stdout);
    assert_eq!(parsed.document.signs.len(), 1);
    assert!(text(&out.stdout).contains(r#"handshape="flat""#));

    let out = signcast(&["sigml", "check", "--hamnosys", "\u{E001}\u{E020}x"], None);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(stderr.starts_with("<hamnosys>:1:3: sign 1:"), "{stderr}");
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let out = signcast(&["sigml", "check", "/nonexistent/x.sigml"], None);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("/nonexistent/x.sigml"));
}
