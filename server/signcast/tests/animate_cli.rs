//! `signcast animate` run as a real process. Argument errors are checked without any avatar;
//! the synthesis runs need `SIGNCAST_REFERENCE` (skipped with a message when it is unset).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

fn reference() -> Option<PathBuf> {
    match std::env::var_os("SIGNCAST_REFERENCE") {
        Some(p) => Some(PathBuf::from(p)),
        None => {
            println!("SIGNCAST_REFERENCE not set: skipping the animate CLI synthesis tests");
            None
        }
    }
}

fn run(args: &[&str], stdin: &[u8]) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_signcast"))
        .arg("animate")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run signcast");
    // A run that fails before reading its input (a bad avatar folder) may close the pipe
    // first: the write then meets a broken pipe, which is not the test's failure.
    if let Err(e) = child.stdin.take().unwrap().write_all(stdin) {
        assert_eq!(
            e.kind(),
            std::io::ErrorKind::BrokenPipe,
            "writing stdin: {e}"
        );
    }
    child.wait_with_output().unwrap()
}

const TWO_SIGNS: &str = r#"<sigml>
  <hamgestural_sign gloss="Up">
    <sign_manual>
      <handconfig handshape="flat" extfidir="o" palmor="d"/>
      <location_bodyarm location="chest"/>
      <directedmotion direction="u"/>
    </sign_manual>
  </hamgestural_sign>
  <hamgestural_sign gloss="broken">
    <sign_manual>
      <handconfig handshape="no-such-shape"/>
    </sign_manual>
  </hamgestural_sign>
  <hamgestural_sign gloss="Circle">
    <sign_manual>
      <handconfig handshape="finger2" extfidir="u" palmor="l"/>
      <circularmotion axis="o"/>
    </sign_manual>
  </hamgestural_sign>
</sigml>"#;

#[test]
fn a_bad_frame_rate_is_refused_before_anything_is_loaded() {
    let out = run(
        &[
            "--avatar-dir",
            "/nonexistent",
            "--avatar",
            "x",
            "--fps",
            "0",
            "-",
        ],
        b"",
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--fps"));
}

#[test]
fn a_missing_avatar_is_an_error_naming_the_folder() {
    let out = run(
        &[
            "--avatar-dir",
            "/nonexistent-avatars",
            "--avatar",
            "nobody",
            "-",
        ],
        b"<sigml/>",
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nonexistent-avatars"));
}

#[test]
fn signs_are_animated_and_a_bad_one_is_reported_and_skipped() {
    let Some(r) = reference() else { return };
    let dir = r.join("avatars");
    let dir = dir.to_str().unwrap();
    let out = run(
        &["--avatar-dir", dir, "--avatar", "anna", "-"],
        TWO_SIGNS.as_bytes(),
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no-such-shape"), "stderr: {err}");
    let cas: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let signs = cas.as_array().unwrap();
    assert_eq!(signs.len(), 2);
    assert_eq!(signs[0]["gloss"], "up");
    assert_eq!(signs[1]["gloss"], "circle");
    let frames = signs[0]["frames"].as_array().unwrap();
    assert!(frames.len() >= 10);
    assert_eq!(frames[0]["bones"].as_array().unwrap().len(), 74);
    assert_eq!(frames[1]["time"], 40);
    // Frame 0 lists every avatar morph channel.
    assert_eq!(frames[0]["morphs"].as_array().unwrap().len(), 51);
}

#[test]
fn null_format_and_corpus_mode() {
    let Some(r) = reference() else { return };
    let dir = r.join("avatars");
    let dir = dir.to_str().unwrap();
    let g = r.join("corpus").join("gsigml");
    let inputs = ["about.sigml", "circle.sigml"].map(|f| g.join(f).to_string_lossy().into_owned());
    let out = run(
        &[
            "--avatar-dir",
            dir,
            "--avatar",
            "anna",
            "--format",
            "null",
            &inputs[0],
            &inputs[1],
        ],
        b"",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let tmp = std::env::temp_dir().join(format!("signcast-animate-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let out = run(
        &[
            "--avatar-dir",
            dir,
            "--avatar",
            "anna",
            "--corpus-out",
            tmp.to_str().unwrap(),
            &inputs[0],
            &inputs[1],
        ],
        b"",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["about", "circle"] {
        let text = std::fs::read_to_string(tmp.join(format!("{name}.cas.json"))).unwrap();
        let cas: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(cas[0]["gloss"], name);
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// The built-in default avatar (no reference material needed): captions and BVH carry the
/// signs that animated, on the clip's timeline.
#[test]
fn vtt_and_bvh_outputs_on_the_default_avatar() {
    let vtt = run(&["--format", "vtt", "-"], TWO_SIGNS.as_bytes());
    let text = String::from_utf8(vtt.stdout).unwrap();
    assert_eq!(vtt.status.code(), Some(1), "the broken sign is reported");
    assert!(text.starts_with("WEBVTT\n"), "{text}");
    let cues: Vec<&str> = text.lines().filter(|l| l.contains(" --> ")).collect();
    assert_eq!(cues.len(), 2, "two signs animated: {text}");
    assert!(
        text.contains("\nup\n") && text.contains("\ncircle\n"),
        "{text}"
    );
    assert!(cues[0].starts_with("00:00:00.000 --> "), "{text}");

    let bvh = run(
        &["--format", "bvh", "--fps", "10", "-"],
        TWO_SIGNS.as_bytes(),
    );
    let text = String::from_utf8(bvh.stdout).unwrap();
    assert!(
        text.starts_with("HIERARCHY\n"),
        "{}",
        &text[..text.len().min(200)]
    );
    let frames: usize = text
        .lines()
        .find_map(|l| l.strip_prefix("Frames:"))
        .map(|n| n.trim().parse().unwrap())
        .unwrap();
    let motion_lines = text
        .lines()
        .skip_while(|l| !l.starts_with("Frame Time:"))
        .count()
        - 1;
    assert_eq!(frames, motion_lines);
    assert!(frames > 5, "{frames} frames at 10 fps");
}

/// A nonmanual code SiGML allows but the avatar does not define (the default avatar has no
/// mouth gesture "D01"): the sign is performed without it, a warning names the sign and the
/// code, and the run succeeds.
#[test]
fn an_undefined_nonmanual_is_a_warning_not_a_failure() {
    let doc = "<sigml><hns_sign gloss=\"mouth\"><hamnosys_nonmanual><hnm_mouthgesture tag=\"D01\"/>\
               </hamnosys_nonmanual><hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/>\
               <hamshoulders/><hammoveo/></hamnosys_manual></hns_sign></sigml>";
    let out = run(&["--format", "null", "-"], doc.as_bytes());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let warning = stderr
        .lines()
        .find(|l| l.contains("warning:"))
        .unwrap_or_else(|| panic!("no warning in {stderr:?}"));
    assert!(
        warning.contains("mouth") && warning.contains("D01"),
        "{warning}"
    );
}
