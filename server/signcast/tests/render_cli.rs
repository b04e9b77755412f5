//! `signcast render` run as a real process on the built-in default avatar: an MP4 with one
//! frame per clip frame, a folder of PNG frames, and clean errors for bad arguments.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

const SIGNS: &str = r#"<sigml>
  <hns_sign gloss="hello"><hamnosys_manual>
    <hamflathand/><hamextfingeru/><hampalml/><hamforehead/><hammover/>
  </hamnosys_manual></hns_sign>
</sigml>"#;

fn signcast(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_signcast"))
        .args(args)
        .output()
        .expect("run signcast")
}

fn no_gpu(out: &std::process::Output) -> bool {
    let err = String::from_utf8_lossy(&out.stderr);
    if out.status.code() == Some(2) && err.contains("mesa-vulkan-drivers") {
        eprintln!("no Vulkan adapter: skipping the render CLI test ({err})");
        return true;
    }
    false
}

#[test]
fn renders_mp4_and_png_frames_with_the_clip_frame_count() {
    let dir = tempdir();
    let sigml = dir.join("hello.sigml");
    std::fs::write(&sigml, SIGNS).unwrap();
    let cas = signcast(&["animate", sigml.to_str().unwrap()]);
    assert!(
        cas.status.success(),
        "{}",
        String::from_utf8_lossy(&cas.stderr)
    );
    let signs: serde_json::Value = serde_json::from_slice(&cas.stdout).unwrap();
    let frames: usize = signs
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["frames"].as_array().unwrap().len())
        .sum();

    let mp4 = dir.join("hello.mp4");
    let out = signcast(&[
        "render",
        sigml.to_str().unwrap(),
        "-o",
        mp4.to_str().unwrap(),
        "--size",
        "320x180",
    ]);
    if no_gpu(&out) {
        return;
    }
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&mp4).unwrap();
    assert_eq!(&bytes[4..8], b"ftyp");
    if let Ok(probe) = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=codec_name,nb_read_frames",
            "-of",
            "csv=p=0",
        ])
        .arg(&mp4)
        .output()
    {
        let text = String::from_utf8_lossy(&probe.stdout).trim().to_string();
        assert_eq!(text, format!("h264,{frames}"), "ffprobe: {text}");
    } else {
        eprintln!("ffprobe not found: skipping the frame count check");
    }

    let png_dir = dir.join("frames");
    let out = signcast(&[
        "render",
        sigml.to_str().unwrap(),
        "-o",
        &format!("{}/", png_dir.display()),
        "--size",
        "160x90",
        "--background",
        "transparent",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names: Vec<_> = std::fs::read_dir(&png_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names.len(), frames);
    assert_eq!(names[0], "frame_00000.png");
}

#[test]
fn bad_arguments_are_refused_and_leave_no_output() {
    let dir = tempdir();
    let sigml = dir.join("hello.sigml");
    std::fs::write(&sigml, SIGNS).unwrap();
    let target = dir.join("x.mp4");
    for (args, want) in [
        (vec!["--size", "big"], "WIDTHxHEIGHT"),
        (vec!["--background", "red"], "RRGGBB"),
        (vec!["--camera", "ceiling"], "ceiling"),
    ] {
        let mut all = vec![
            "render",
            sigml.to_str().unwrap(),
            "-o",
            target.to_str().unwrap(),
        ];
        all.extend(args);
        let out = signcast(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{all:?}");
        assert!(err.contains(want), "{all:?}: {err}");
        assert!(!Path::new(&target).exists(), "no partial output");
    }
}

fn tempdir() -> std::path::PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "signcast-render-cli-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
