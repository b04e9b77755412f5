//! Load time of one reference avatar (avatardef binary, three XML files plus COMMON, texture),
//! median of N runs, printed in milliseconds.
//!
//! ```text
//! SIGNCAST_REFERENCE=/work/shared/reference cargo bench -p signcast-avatar --bench load
//! ```
//! Optional: `SIGNCAST_BENCH_AVATAR` (default `anna`), `SIGNCAST_BENCH_RUNS` (default 30).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::time::Instant;

use signcast_avatar::asd::Asd;
use signcast_avatar::avatar::Avatar;
use signcast_avatar::config::Config;
use signcast_avatar::nonmanuals::Nonmanuals;
use signcast_avatar::{avatardef, texture, validate};

fn main() {
    let Some(root) = std::env::var_os("SIGNCAST_REFERENCE").map(PathBuf::from) else {
        println!("SIGNCAST_REFERENCE not set: skipping the load benchmark");
        return;
    };
    let name = std::env::var("SIGNCAST_BENCH_AVATAR").unwrap_or_else(|_| "anna".into());
    let runs: usize = std::env::var("SIGNCAST_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(30)
        .max(1);
    let dir = root.join("avatars").join(&name);
    // Warm the file cache once so that runs measure parsing, not the disk.
    let avatar = Avatar::load(&dir, None).expect("load");

    let mut load_ms = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t = Instant::now();
        let a = Avatar::load(&dir, None).expect("load");
        load_ms.push(t.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(a);
    }
    let mut validate_ms = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t = Instant::now();
        std::hint::black_box(validate::validate(&avatar));
        validate_ms.push(t.elapsed().as_secs_f64() * 1e3);
    }
    println!(
        "load {name}: median {:.2} ms, min {:.2} ms over {runs} runs (all four files + texture)",
        median(&mut load_ms),
        min(&load_ms)
    );
    // Where the time goes: each file on its own (bytes already in memory).
    let def_bytes = std::fs::read(dir.join("avatardef.jarp")).expect("avatardef");
    let text = |f: &str| std::fs::read_to_string(dir.join(f)).expect(f);
    let (asd, cfg, common, nm) = (
        text("asd.xml"),
        text("config.xml"),
        std::fs::read_to_string(root.join("avatars/COMMON/config.xml")).expect("COMMON"),
        text("nonmanuals.xml"),
    );
    let stages: [(&str, &dyn Fn()); 5] = [
        ("avatardef", &|| {
            std::hint::black_box(avatardef::read(&def_bytes).expect("read"));
        }),
        ("asd.xml", &|| {
            std::hint::black_box(Asd::parse(&asd).expect("asd"));
        }),
        ("config.xml+COMMON", &|| {
            std::hint::black_box(Config::parse(&cfg, &common).expect("config"));
        }),
        ("nonmanuals.xml", &|| {
            std::hint::black_box(Nonmanuals::parse(&nm).expect("nonmanuals"));
        }),
        ("texture", &|| {
            std::hint::black_box(texture::load(&dir, &avatar.def.texture).expect("texture"));
        }),
    ];
    for (stage, run) in stages {
        let mut ms: Vec<f64> = (0..runs)
            .map(|_| {
                let t = Instant::now();
                run();
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        println!("  {stage:<18} median {:.2} ms", median(&mut ms));
    }
    println!(
        "validate {name}: median {:.2} ms, min {:.2} ms over {runs} runs",
        median(&mut validate_ms),
        min(&validate_ms)
    );
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}
