//! Synthesis speed over the visible corpus on avatar anna (needs `SIGNCAST_REFERENCE`).
//!
//! (a) end to end, SiGML bytes in → CAS JSON bytes out, all signs in one process;
//! (b) synthesis and sampling only (documents parsed beforehand, every frame sampled at 25 fps
//!     and discarded — what `signcast animate --format null` does).
//! Both print frames per CPU-second. `cargo bench -p signcast-synth --bench synth -- --out DIR`
//! also writes DIR/NAME.cas.json for every corpus sign (for tools/cascmp.py).

use std::path::{Path, PathBuf};
use std::time::Instant;

use signcast_avatar::Avatar;

// The allocator the signcast binary uses, so the figures are the binary's.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use signcast_synth::{Options, Rig, synthesize_with};

/// CPU time of this (single-threaded) benchmark's thread in seconds, from
/// `CLOCK_THREAD_CPUTIME_ID`: exact to the nanosecond, where /proc/self/schedstat moves in
/// scheduler ticks (4 ms here, 2 % of part (b)). Wall time on other systems.
fn cpu_seconds(start: Instant) -> f64 {
    #[cfg(unix)]
    {
        let _ = start;
        let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
        t.tv_sec as f64 + t.tv_nsec as f64 / 1e9
    }
    #[cfg(not(unix))]
    start.elapsed().as_secs_f64()
}

fn main() {
    let Ok(reference) = std::env::var("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping the synthesis benchmark");
        return;
    };
    let args: Vec<String> = std::env::args().collect();
    let out_dir = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from);
    let reference = PathBuf::from(reference);
    let avatars = reference.join("avatars");
    let avatar = match Avatar::load(
        &avatars.join("anna"),
        Some(&avatars.join("COMMON").join("config.xml")),
    ) {
        Ok(a) => a,
        Err(e) => {
            println!("cannot load anna: {e}");
            return;
        }
    };
    let rig = match Rig::from_avatar(&avatar) {
        Ok(r) => r,
        Err(e) => {
            println!("cannot build the rig: {e}");
            return;
        }
    };
    let corpus = reference.join("corpus").join("gsigml");
    let mut inputs: Vec<(String, Vec<u8>)> = Vec::new();
    if let Ok(rd) = std::fs::read_dir(&corpus) {
        for e in rd.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "sigml")
                && let Ok(b) = std::fs::read(&p)
            {
                inputs.push((stem(&p), b));
            }
        }
    }
    inputs.sort();
    let options = Options { fps: 25.0 };
    // `--part a|b|c` runs one part only (for profiling).
    let part = args
        .iter()
        .position(|a| a == "--part")
        .and_then(|i| args.get(i + 1))
        .cloned();
    let runs = |p: &str| part.as_deref().is_none_or(|x| x == p);

    // (a) end to end.
    let passes = if runs("a") { 3 } else { 0 };
    let t = Instant::now();
    let c0 = cpu_seconds(t);
    let mut frames = 0usize;
    let mut bytes = 0usize;
    let mut failed = 0usize;
    let mut buf: Vec<u8> = Vec::with_capacity(1 << 20);
    for pass in 0..passes {
        for (name, input) in &inputs {
            let parsed = signcast_sigml::parse(input);
            let s = synthesize_with(&parsed.document, &rig, &options);
            failed += s.failures.len();
            buf.clear();
            signcast_clip::cas::write_vec(&s.clip, 25.0, &mut buf);
            bytes += buf.len();
            frames += s.clip.frame_count(25.0);
            if pass == 0
                && let Some(dir) = &out_dir
            {
                let _ = std::fs::create_dir_all(dir);
                let _ = std::fs::write(dir.join(format!("{name}.cas.json")), &buf);
            }
        }
    }
    let cpu = (cpu_seconds(t) - c0).max(1e-9);
    println!(
        "(a) end to end: {} documents x {passes}, {frames} frames, {:.1} MB CAS, {failed} failed signs, {:.3} CPU-s, {:.0} frames per CPU-second ({:.1}x Animgen's 3,700)",
        inputs.len(),
        bytes as f64 / 1e6,
        cpu,
        frames as f64 / cpu,
        frames as f64 / cpu / 3700.0
    );

    // (b) synthesis + sampling only.
    let docs: Vec<_> = inputs
        .iter()
        .map(|(_, b)| signcast_sigml::parse(b).document)
        .collect();
    let passes = if runs("b") { 10 } else { 0 };
    let t = Instant::now();
    let c0 = cpu_seconds(t);
    let mut frames = 0usize;
    let mut pose = signcast_clip::Pose::default();
    for _ in 0..passes {
        for doc in &docs {
            let s = synthesize_with(doc, &rig, &options);
            let mut it = s.clip.frames(25.0);
            while it.next_into(&mut pose).is_some() {
                frames += 1;
            }
        }
    }
    std::hint::black_box(&pose);
    let cpu = (cpu_seconds(t) - c0).max(1e-9);
    println!(
        "(b) synthesis + sampling: {frames} frames, {:.3} CPU-s, {:.0} frames per CPU-second",
        cpu,
        frames as f64 / cpu
    );

    // (c) sampling alone (clips made beforehand).
    let clips: Vec<_> = docs
        .iter()
        .map(|d| synthesize_with(d, &rig, &options).clip)
        .collect();
    let passes = if runs("c") { 40 } else { 0 };
    let t = Instant::now();
    let c0 = cpu_seconds(t);
    let mut frames = 0usize;
    for _ in 0..passes {
        for clip in &clips {
            let mut it = clip.frames(25.0);
            while it.next_into(&mut pose).is_some() {
                frames += 1;
            }
        }
    }
    std::hint::black_box(&pose);
    let cpu = (cpu_seconds(t) - c0).max(1e-9);
    println!(
        "(c) sampling alone: {frames} frames, {:.3} CPU-s, {:.0} frames per CPU-second",
        cpu,
        frames as f64 / cpu
    );
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}
