//! Render a glb with a simple arm motion (or its rest pose) to MP4, PNG frames, APNG or GIF.
//!
//! ```sh
//! cargo run --release -p signcast-render --example render_glb -- \
//!     /work/shared/assets/default-avatar/avatar.glb out.mp4 --size 1280x720 --seconds 3
//! ```
//! Options: `--size WxH`, `--fps N`, `--seconds S`, `--camera upper-body|face|full-body`,
//! `--msaa 1|4`, `--still` (rest pose), `--morph NAME=WEIGHT` (repeatable), `--transparent`,
//! `--frame N` (write only frame N as a PNG).

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use glam::{Quat, Vec3};
use signcast_clip::{BoneTrack, Clip, Curve, MorphTrack};
use signcast_render::{
    Background, Camera, CameraPreset, MemorySink, RenderModel, RenderOptions, RenderSettings,
    Renderer, encode_png, render_to_file,
};

/// A greeting-like motion: the right arm rises to the side, the elbow bends, the hand waves.
fn wave(model: &RenderModel, seconds: f32) -> Result<Clip> {
    let key_times: Vec<f32> = (0..=12).map(|i| i as f32 * seconds / 12.0).collect();
    let s = |i: usize| (i as f32 / 12.0 * 4.0).min(1.0);
    let track = |bone: &str, f: &dyn Fn(usize) -> Quat| -> Result<BoneTrack> {
        let values = (0..key_times.len())
            .map(|i| {
                model
                    .local_rotation_turned(bone, f(i))
                    .with_context(|| format!("the model has no bone {bone}"))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(BoneTrack {
            bone: bone.into(),
            rest_translation: Vec3::ZERO,
            rotation: Curve::new(key_times.clone(), values)?,
        })
    };
    let bones = vec![
        track("RUPA", &|i| {
            Quat::from_rotation_z(-1.1 * s(i)) * Quat::from_rotation_x(-0.4 * s(i))
        })?,
        track("RLRA", &|i| Quat::from_rotation_x(-1.9 * s(i)))?,
        track("RWRI", &|i| {
            let phase = if i >= 3 { (i as f32 * 1.6).sin() } else { 0.0 };
            Quat::from_rotation_z(0.5 * phase)
        })?,
    ];
    Ok(Clip {
        bones,
        morphs: vec![],
        signs: vec![],
        duration: seconds,
    })
}

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let mut positional = Vec::new();
    let mut settings = RenderSettings::default();
    let (mut seconds, mut still, mut frame) = (3.0f32, false, None);
    let mut msaa = None;
    let mut morphs = Vec::new();
    while let Some(a) = args.next() {
        let mut value = || args.next().with_context(|| format!("{a} needs a value"));
        match a.as_str() {
            "--size" => {
                let v = value()?;
                let (w, h) = v.split_once('x').context("--size WxH")?;
                let (w, h) = (w.parse()?, h.parse()?);
                let keep = settings.clone();
                settings = RenderSettings {
                    camera: keep.camera,
                    background: keep.background,
                    ..RenderSettings::new(w, h, keep.fps)
                };
            }
            "--fps" => settings.fps = value()?.parse()?,
            "--seconds" => seconds = value()?.parse()?,
            "--camera" => settings.camera = Camera::Preset(value()?.parse::<CameraPreset>()?),
            "--msaa" => msaa = Some(value()?.parse()?),
            "--frame" => frame = Some(value()?.parse::<usize>()?),
            "--still" => still = true,
            "--morph" => {
                let v = value()?;
                let (name, w) = v.split_once('=').context("--morph NAME=WEIGHT")?;
                morphs.push(MorphTrack {
                    morph: name.into(),
                    weight: Curve::constant(w.parse()?),
                });
            }
            "--transparent" => settings.background = Background::Transparent,
            _ if a.starts_with("--") => bail!("unknown option {a}"),
            _ => positional.push(a),
        }
    }
    if let Some(m) = msaa {
        settings.msaa = m;
    }
    let [glb, out] = <[String; 2]>::try_from(positional)
        .map_err(|_| anyhow::anyhow!("usage: render_glb AVATAR.glb OUT [options]"))?;
    let bytes = std::fs::read(&glb).with_context(|| format!("reading {glb}"))?;
    let model = RenderModel::from_glb(&bytes)?;
    let mut clip = if still {
        Clip {
            bones: vec![],
            morphs: vec![],
            signs: vec![],
            duration: seconds,
        }
    } else {
        wave(&model, seconds)?
    };
    clip.morphs = morphs;
    let mut renderer = match Renderer::new(&RenderOptions::default()) {
        Ok(r) => r,
        Err(e) if e.is_no_gpu() => {
            eprintln!("{e}");
            std::process::exit(2);
        }
        Err(e) => return Err(e.into()),
    };
    let out = PathBuf::from(out);
    if let Some(n) = frame {
        let mut sink = MemorySink::default();
        renderer.render_clip(&model, &clip, &settings, &mut sink)?;
        let rgba = sink.frames.get(n).context("no such frame")?;
        let mut png = Vec::new();
        let transparent = settings.background == Background::Transparent;
        encode_png(&mut png, settings.width, settings.height, rgba, transparent)?;
        std::fs::write(&out, png)?;
    } else {
        let stats = render_to_file(&mut renderer, &model, &clip, &settings, &out, None)?;
        println!(
            "{} frames {}x{} msaa {} in {:.2} s ({:.1} fps) on {} -> {}",
            stats.frames,
            settings.width,
            settings.height,
            settings.msaa,
            stats.seconds,
            stats.frames as f64 / stats.seconds,
            renderer.adapter_name(),
            out.display()
        );
    }
    Ok(())
}
