//! Skinning time per frame for the CC0 default avatar (9,800 vertices, 76 joints, 111 morphs):
//! every joint rotated and a few morphs on, as in signing. Prints mean and p95 per frame.
//! `cargo bench -p signcast-client --bench skinning` (reads avatars/default-source/avatar.glb).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::time::Instant;

use glam::Quat;
use signcast_client::Model;

fn main() {
    let path = std::env::var_os("SIGNCAST_DEFAULT_AVATAR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../../avatars/default-source/avatar.glb")
        });
    let Ok(bytes) = std::fs::read(&path) else {
        println!(
            "default avatar not found at {}: skipping (set SIGNCAST_DEFAULT_AVATAR)",
            path.display()
        );
        return;
    };
    let t0 = Instant::now();
    let model = Model::from_glb(&bytes).expect("default avatar glb");
    println!(
        "load: {:.1} ms, {} vertices, {} morphs",
        t0.elapsed().as_secs_f64() * 1e3,
        model.vertex_count(),
        model.morph_names().len()
    );
    let joints: Vec<String> = model.joint_names().iter().map(|s| s.to_string()).collect();
    let morphs: Vec<String> = model.morph_names().to_vec();
    let binding = model.bind(&joints, &morphs);
    let mut skinner = model.skinner();
    let frames = 2000;
    let mut times = Vec::with_capacity(frames);
    let mut checksum = 0.0f32;
    for f in 0..frames {
        let t = f as f32 / 25.0;
        let rotations: Vec<Quat> = (0..joints.len())
            .map(|j| {
                Quat::from_rotation_x(0.2 * (t + j as f32).sin())
                    * Quat::from_rotation_z(0.1 * t.cos())
            })
            .collect();
        // Four morphs on at once (mouth and brows), the rest off.
        let weights: Vec<f32> = (0..morphs.len())
            .map(|m| {
                if m % 28 == 0 {
                    0.5 + 0.5 * t.sin()
                } else {
                    0.0
                }
            })
            .collect();
        let start = Instant::now();
        skinner.set_pose(&binding, &rotations, &weights);
        let mesh = skinner.skin();
        times.push(start.elapsed().as_secs_f64());
        checksum += mesh.positions.first().map_or(0.0, |p| p.x);
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let p95 = times[times.len() * 95 / 100];
    println!(
        "skinning per frame (one core): mean {:.3} ms, median {:.3} ms, p95 {:.3} ms over {frames} frames (target <= 0.5 ms) [checksum {checksum:.3}]",
        mean * 1e3,
        times[times.len() / 2] * 1e3,
        p95 * 1e3
    );
}
