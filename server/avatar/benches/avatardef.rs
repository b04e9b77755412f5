//! Read and write time of anna's avatardef (and its glTF export), printed in ms.
//!
//! `SIGNCAST_REFERENCE=/work/shared/reference cargo bench -p signcast-avatar --bench avatardef`

use signcast_avatar::{avatardef, gltf_export, texture};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

/// Median of `runs` timings of `f`, in ms.
fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let Some(root) = std::env::var_os("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping avatardef benchmark");
        return;
    };
    let dir = PathBuf::from(root).join("avatars/anna");
    let bytes = match std::fs::read(dir.join("avatardef.jarp")) {
        Ok(b) => b,
        Err(e) => {
            println!("cannot read anna's avatardef: {e}");
            return;
        }
    };
    let def = match avatardef::read(&bytes) {
        Ok(d) => d,
        Err(e) => {
            println!("anna's avatardef does not read: {e}");
            return;
        }
    };
    let runs = 30;
    let read = median_ms(runs, || {
        black_box(avatardef::read(black_box(&bytes)).ok());
    });
    let write = median_ms(runs, || {
        black_box(avatardef::write(black_box(&def)));
    });
    let stats = median_ms(runs, || {
        black_box(def.meshes.first().map(|m| m.stats()));
    });
    println!("anna avatardef: {} bytes", bytes.len());
    println!("read   {read:8.3} ms (median of {runs})");
    println!("write  {write:8.3} ms (median of {runs})");
    println!("stats  {stats:8.3} ms (triangles, parts, links; median of {runs})");
    if let Ok(tex) = texture::load(&dir, &def.texture) {
        let opts = gltf_export::ExportOptions {
            metres_per_unit: None,
            name: "anna".into(),
        };
        let glb = median_ms(10, || {
            black_box(gltf_export::to_glb(&def, Some(&tex.png), &opts).ok());
        });
        println!("export {glb:8.3} ms (glb with texture; median of 10)");
    }
}
