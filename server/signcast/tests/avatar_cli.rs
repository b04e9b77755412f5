//! `signcast avatar …` run as a real process on a reference avatar and on a broken copy.
//! Skipped (with a message) when `SIGNCAST_REFERENCE` is not set.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn reference() -> Option<PathBuf> {
    match std::env::var_os("SIGNCAST_REFERENCE") {
        Some(p) => Some(PathBuf::from(p)),
        None => {
            println!("SIGNCAST_REFERENCE not set: skipping the avatar CLI tests");
            None
        }
    }
}

fn signcast(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_signcast"))
        .args(args)
        .output()
        .expect("run signcast")
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("signcast-avatar-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn inspect_json_has_numeric_counts() {
    let Some(root) = reference() else { return };
    let anna = root.join("avatars/anna");
    let out = signcast(&[
        "avatar".as_ref(),
        "inspect".as_ref(),
        anna.as_os_str(),
        "--json".as_ref(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // arp-format.md: anna has 4649 points (plus 569 seam duplicates), 74 bones, 51 morphs.
    assert_eq!(v["vertices"].as_u64(), Some(4649));
    assert_eq!(v["bones"].as_u64(), Some(74));
    assert_eq!(v["morphs"].as_u64(), Some(51));
    assert_eq!(v["sites"].as_u64(), Some(391));
    let tris = v["triangles"].as_u64().unwrap();
    assert!((9000..10000).contains(&tris), "{tris}");
    let max_links = v["max_links"].as_u64().unwrap();
    assert!((1..=4).contains(&max_links));
    assert_eq!(v["bone_names"].as_array().unwrap().len(), 74);
    assert_eq!(v["texture"]["file"].as_str(), Some("anna.png"));
}

#[test]
fn validate_exits_zero_on_a_reference_avatar_and_prints_warnings() {
    let Some(root) = reference() else { return };
    let anna = root.join("avatars/anna");
    let out = signcast(&["avatar".as_ref(), "validate".as_ref(), anna.as_os_str()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("warning[zero-weight-links]"), "{stdout}");
    assert!(stdout.contains("0 errors"), "{stdout}");

    let out = signcast(&[
        "avatar".as_ref(),
        "validate".as_ref(),
        anna.as_os_str(),
        "--json".as_ref(),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["errors"].as_u64(), Some(0));
    assert!(
        v["findings"]
            .as_array()
            .unwrap()
            .iter()
            .all(|f| f["severity"] == "warning")
    );
}

/// Copies the files of an avatar folder and COMMON into `dest` (as `dest/anna`, `dest/COMMON`).
fn copy_avatar(root: &Path, dest: &Path) -> PathBuf {
    for sub in ["anna", "COMMON"] {
        let from = root.join("avatars").join(sub);
        let to = dest.join(sub);
        std::fs::create_dir_all(&to).unwrap();
        for entry in std::fs::read_dir(&from).unwrap() {
            let p = entry.unwrap().path();
            if p.is_file() {
                std::fs::copy(&p, to.join(p.file_name().unwrap())).unwrap();
            }
        }
    }
    dest.join("anna")
}

#[test]
fn truncated_avatardef_gives_a_clean_error_with_exit_code_2() {
    let Some(root) = reference() else { return };
    let tmp = temp_dir("broken");
    let anna = copy_avatar(&root, &tmp);
    let def = anna.join("avatardef.jarp");
    let bytes = std::fs::read(&def).unwrap();
    std::fs::write(&def, &bytes[..bytes.len() / 3]).unwrap();
    for cmd in ["inspect", "validate"] {
        let out = signcast(&["avatar".as_ref(), cmd.as_ref(), anna.as_os_str()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {stderr}");
        assert!(stderr.contains("avatardef.jarp"), "{cmd}: {stderr}");
        assert!(stderr.contains("byte"), "{cmd}: {stderr}");
        assert!(!stderr.contains("panicked"), "{cmd}: {stderr}");
    }
    // A failed write-arp leaves no output file behind.
    let out_file = tmp.join("out.jarp");
    let out = signcast(&[
        "avatar".as_ref(),
        "write-arp".as_ref(),
        anna.as_os_str(),
        out_file.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!out_file.exists());
    std::fs::remove_dir_all(&tmp).unwrap();
}

#[test]
fn write_arp_reproduces_the_file_and_common_can_be_given() {
    let Some(root) = reference() else { return };
    let tmp = temp_dir("write");
    let anna = root.join("avatars/anna");
    let common = root.join("avatars/COMMON/config.xml");
    let out_file = tmp.join("anna.jarp");
    let out = signcast(&[
        "avatar".as_ref(),
        "write-arp".as_ref(),
        anna.as_os_str(),
        out_file.as_os_str(),
        "--common".as_ref(),
        common.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read(&out_file).unwrap(),
        std::fs::read(anna.join("avatardef.jarp")).unwrap()
    );
    // A missing COMMON is an error naming it.
    let missing = tmp.join("nope/config.xml");
    let out = signcast(&[
        "avatar".as_ref(),
        "inspect".as_ref(),
        anna.as_os_str(),
        "--common".as_ref(),
        missing.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope/config.xml"));
    std::fs::remove_dir_all(&tmp).unwrap();
}

#[test]
fn export_gltf_writes_a_glb() {
    let Some(root) = reference() else { return };
    let tmp = temp_dir("glb");
    let anna = root.join("avatars/anna");
    let out_file = tmp.join("anna.glb");
    let out = signcast(&[
        "avatar".as_ref(),
        "export-gltf".as_ref(),
        anna.as_os_str(),
        out_file.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let glb = std::fs::read(&out_file).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    let declared = u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize;
    assert_eq!(declared, glb.len());
    std::fs::remove_dir_all(&tmp).unwrap();
}

#[test]
fn validate_exits_one_when_a_required_site_is_missing() {
    let Some(root) = reference() else { return };
    let tmp = temp_dir("nosite");
    let anna = copy_avatar(&root, &tmp);
    let asd = std::fs::read_to_string(anna.join("asd.xml")).unwrap();
    let without: String = asd
        .lines()
        .filter(|l| !l.contains("\"S-nose-C\""))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(without.len() < asd.len());
    std::fs::write(anna.join("asd.xml"), without).unwrap();
    let out = signcast(&["avatar".as_ref(), "validate".as_ref(), anna.as_os_str()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("error[missing-required-site]") && stdout.contains("S-nose-C"),
        "{stdout}"
    );
    assert!(stdout.contains("warning[zero-weight-links]"), "{stdout}");
    std::fs::remove_dir_all(&tmp).unwrap();
}
