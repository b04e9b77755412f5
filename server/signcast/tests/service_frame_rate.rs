//! The service keys a clip at the frame rate it is asked for, as `signcast animate --fps`
//! does: the real server (built-in default avatar, loopback) and the CLI, both at 50 fps, give
//! the same CAS frames, and no frame is merely the blend of its neighbours (what keys at 25 per
//! second sampled at 50 give).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod service_support;

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

use service_support::{Server, post_json};

const SIGML: &str = "<sigml><hns_sign gloss=\"up\"><hamnosys_manual><hamflathand/>\
    <hamextfingeru/><hampalml/><hamshoulders/><hammoveo/><hamrepeatfromstart/>\
    </hamnosys_manual></hns_sign></sigml>";

/// (bone, rotation) of every frame of a CAS document.
fn frames(cas: &serde_json::Value) -> Vec<Vec<(String, [f64; 4])>> {
    cas.as_array()
        .unwrap()
        .iter()
        .flat_map(|s| s["frames"].as_array().unwrap().iter())
        .map(|f| {
            f["bones"]
                .as_array()
                .unwrap()
                .iter()
                .map(|b| {
                    let r: Vec<f64> = b["rot"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|v| v.as_f64().unwrap())
                        .collect();
                    (
                        b["id4cc"].as_str().unwrap().to_string(),
                        [r[0], r[1], r[2], r[3]],
                    )
                })
                .collect()
        })
        .collect()
}

/// The largest difference between the two documents' rotations of the same bone in the same
/// frame (q and −q are one rotation).
fn largest_difference(a: &[Vec<(String, [f64; 4])>], b: &[Vec<(String, [f64; 4])>]) -> f64 {
    assert_eq!(a.len(), b.len(), "frame counts");
    let mut worst = 0.0_f64;
    for (fa, fb) in a.iter().zip(b) {
        for (name, qa) in fa {
            let (_, qb) = fb.iter().find(|(n, _)| n == name).expect("same bones");
            let same = (0..4).map(|k| (qa[k] - qb[k]).abs()).fold(0.0, f64::max);
            let flip = (0..4).map(|k| (qa[k] + qb[k]).abs()).fold(0.0, f64::max);
            worst = worst.max(same.min(flip));
        }
    }
    worst
}

#[test]
fn the_service_keys_at_the_requested_frame_rate_as_the_cli_does() {
    let avatars = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars");
    let server = Server::start(&avatars, &[]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_signcast"))
        .args(["animate", "--fps", "50", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run signcast animate");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(SIGML.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cli = frames(&cli);

    let (status, cas) = post_json(
        server.http,
        "/v1/animate?format=cas",
        &serde_json::json!({"avatar": "default", "sigml": SIGML, "fps": 50}),
    );
    assert_eq!(status, 200, "{cas}");
    let service = frames(&cas);
    assert!(service.len() > 20, "{} frames", service.len());
    // CAS rounds to 5 decimals: the two paths agree to the last one.
    let worst = largest_difference(&service, &cli);
    assert!(worst <= 1.5e-5, "service vs CLI at 50 fps: {worst}");
    // Keyed at 25 and sampled at 50, each odd frame would be the normalised mean of its
    // neighbours (the midpoint of two keys); keyed at 50 it is the pose at its own time, off
    // that mean wherever the motion speeds up or slows down.
    let mut off_mean = 0.0_f64;
    for w in service.windows(3).step_by(2) {
        for (k, (_, q)) in w[1].iter().enumerate() {
            let (a, b) = (w[0][k].1, w[2][k].1);
            let sign = if (0..4).map(|i| a[i] * b[i]).sum::<f64>() < 0.0 {
                -1.0
            } else {
                1.0
            };
            let m: Vec<f64> = (0..4).map(|i| (a[i] + sign * b[i]) * 0.5).collect();
            let n = m.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
            let d = (0..4).map(|i| (q[i] - m[i] / n).abs()).fold(0.0, f64::max);
            let d_flip = (0..4).map(|i| (q[i] + m[i] / n).abs()).fold(0.0, f64::max);
            off_mean = off_mean.max(d.min(d_flip));
        }
    }
    assert!(
        off_mean > 1e-3,
        "odd frames are midpoints of their neighbours ({off_mean}): keyed at 25, not 50"
    );
}
