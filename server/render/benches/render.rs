//! Frames per second of whole renders (skinning, morphs, draw, readback, H.264 encoding and
//! MP4 muxing into memory) at three sizes and both MSAA settings, and the real-time factor
//! at 25 fps.
//!
//! ```sh
//! cargo bench -p signcast-render --bench render            # default avatar from shared/
//! SIGNCAST_DEFAULT_AVATAR=path/to/avatar.glb cargo bench -p signcast-render --bench render
//! ```
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::time::Instant;

use glam::{Quat, Vec3};
use signcast_clip::{BoneTrack, Clip, Curve, MorphTrack};
use signcast_render::{
    FrameImage, FrameSink, MemorySink, Mp4Sink, RenderError, RenderModel, RenderOptions,
    RenderSettings, Renderer, VideoInfo,
};

/// Takes frames and drops them: the cost of drawing and reading back alone.
struct NullSink;

impl FrameSink for NullSink {
    fn begin(&mut self, _: &VideoInfo) -> Result<(), RenderError> {
        Ok(())
    }
    fn frame(&mut self, f: &FrameImage<'_>) -> Result<(), RenderError> {
        std::hint::black_box(f.rgba.first());
        Ok(())
    }
    fn finish(&mut self) -> Result<(), RenderError> {
        Ok(())
    }
}

fn avatar() -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    [
        std::env::var_os("SIGNCAST_DEFAULT_AVATAR").map(PathBuf::from),
        Some(root.join("avatars/default-source/avatar.glb")),
        Some(root.join("../shared/assets/default-avatar/avatar.glb")),
    ]
    .into_iter()
    .flatten()
    .find(|p| p.is_file())
}

/// Both arms moving through the signing space with the mouth opening and closing: every
/// frame has new bone matrices and two active morphs.
fn signing_like(model: &RenderModel, seconds: f32) -> Clip {
    let n = 16;
    let times: Vec<f32> = (0..=n).map(|i| i as f32 * seconds / n as f32).collect();
    let track = |bone: &str, f: &dyn Fn(f32) -> Quat| BoneTrack {
        bone: bone.into(),
        rest_translation: Vec3::ZERO,
        rotation: Curve::new(
            times.clone(),
            times
                .iter()
                .map(|t| model.local_rotation_turned(bone, f(*t)).unwrap())
                .collect(),
        )
        .unwrap(),
    };
    let wave = |t: f32| (t * 3.0).sin() * 0.5 + 0.5;
    Clip {
        bones: vec![
            track("RUPA", &|t| {
                Quat::from_rotation_z(-0.4 * wave(t)) * Quat::from_rotation_x(-0.8 * wave(t))
            }),
            track("RLRA", &|t| Quat::from_rotation_x(-2.0 * wave(t))),
            track("LUPA", &|t| Quat::from_rotation_x(-0.6 * wave(t + 1.0))),
            track("LLRA", &|t| Quat::from_rotation_x(-1.6 * wave(t + 1.0))),
        ],
        morphs: ["jawOpen", "aaa"]
            .iter()
            .map(|m| MorphTrack {
                morph: (*m).into(),
                weight: Curve::new(times.clone(), times.iter().map(|t| wave(t * 2.0)).collect())
                    .unwrap(),
            })
            .collect(),
        signs: vec![],
        duration: seconds,
    }
}

/// CPU seconds used by this process so far, all threads (lavapipe rasterises on its own
/// threads), from /proc; `None` elsewhere. Clock ticks are 100 Hz on Linux.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // After the command: state is field 3, utime 14 and stime 15 (1-based in proc(5)).
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// CPU milliseconds per frame since `since`, as text.
fn cpu_ms(since: Option<f64>, frames: usize) -> String {
    match (since, cpu_seconds()) {
        (Some(a), Some(b)) => format!("{:.1}", (b - a) * 1000.0 / frames.max(1) as f64),
        _ => "-".into(),
    }
}

fn main() {
    let Some(path) = avatar() else {
        println!("default avatar glb not found (set SIGNCAST_DEFAULT_AVATAR): no benchmark");
        return;
    };
    let model = RenderModel::from_glb(&std::fs::read(&path).unwrap()).unwrap();
    let mut renderer = match Renderer::new(&RenderOptions::default()) {
        Ok(r) => r,
        Err(e) => {
            println!("{e}: no benchmark");
            return;
        }
    };
    let seconds: f32 = std::env::var("BENCH_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4.0);
    let clip = signing_like(&model, seconds);
    let (v, t) = model.counts();
    println!(
        "adapter: {}; model: {v} vertices, {t} triangles, {} morphs; clip {seconds} s at 25 fps",
        renderer.adapter_name(),
        model.morph_names().len()
    );
    println!(
        "{:>10} {:>5} {:>7} {:>11} {:>11} {:>11} {:>9} {:>10} {:>10} {:>7}",
        "size",
        "msaa",
        "frames",
        "render fps",
        "render CPU",
        "encode CPU",
        "mp4 fps",
        "RT factor",
        "total CPU",
        "Mbit/s"
    );
    for (w, h) in [(640u32, 360u32), (1280, 720), (1920, 1080)] {
        for msaa in [1u32, 4] {
            let settings = RenderSettings {
                msaa,
                ..RenderSettings::new(w, h, 25.0)
            };
            // Warm-up: targets, pipelines and the model upload happen once per setting.
            let warm = Clip {
                duration: 0.2,
                ..clip.clone()
            };
            renderer
                .render_clip(&model, &warm, &settings, &mut MemorySink::default())
                .unwrap();

            let start = Instant::now();
            let cpu0 = cpu_seconds();
            let frames = renderer
                .render_clip(&model, &clip, &settings, &mut NullSink)
                .unwrap()
                .frames;
            let render_fps = frames as f64 / start.elapsed().as_secs_f64();
            let render_cpu = cpu_ms(cpu0, frames);

            // Encoding alone, on frames rendered beforehand.
            let mut mem = MemorySink::default();
            renderer
                .render_clip(&model, &clip, &settings, &mut mem)
                .unwrap();
            let info = mem.info.unwrap();
            let mut sink = Mp4Sink::new(Vec::new());
            let cpu0 = cpu_seconds();
            sink.begin(&info).unwrap();
            for (index, rgba) in mem.frames.iter().enumerate() {
                sink.frame(&FrameImage {
                    index,
                    width: w,
                    height: h,
                    rgba,
                })
                .unwrap();
            }
            sink.finish().unwrap();
            let encode_cpu = cpu_ms(cpu0, frames);
            drop(mem);

            let start = Instant::now();
            let cpu0 = cpu_seconds();
            let mut mp4 = Vec::new();
            renderer
                .render_clip(&model, &clip, &settings, &mut Mp4Sink::new(&mut mp4))
                .unwrap();
            let fps = frames as f64 / start.elapsed().as_secs_f64();
            let total_cpu = cpu_ms(cpu0, frames);
            println!(
                "{:>10} {:>5} {:>7} {:>11.1} {:>11} {:>11} {:>9.1} {:>9.2}x {:>10} {:>7.2}",
                format!("{w}x{h}"),
                msaa,
                frames,
                render_fps,
                render_cpu,
                encode_cpu,
                fps,
                fps / 25.0,
                total_cpu,
                mp4.len() as f64 * 8.0 / 1e6 / f64::from(seconds)
            );
        }
    }
    println!(
        "render fps: draw + readback into a sink that drops frames (wall clock); CPU columns: \
         ms of CPU per frame, all threads (lavapipe rasterises on its own threads), for that \
         run: render, H.264 + MP4 alone, and the whole mp4 render; mp4 fps: whole render with \
         encoding (wall clock); RT factor: mp4 fps / 25"
    );
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        println!("load average during the run: {}", load.trim());
    }
}
