//! `signcast render`: SiGML in, a video (MP4), animated PNG/GIF, or PNG frames out.
//!
//! ```text
//! signcast render sign.sigml -o sign.mp4                       # the built-in default avatar
//! signcast render --avatar-dir ../shared/reference/avatars --avatar anna sign.sigml -o frames/
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use signcast_render::{
    Background, Camera, CameraPreset, RenderModel, RenderOptions, RenderSettings, Renderer,
};
use signcast_synth::Options;

use crate::animate_cmd::read_input;

/// Arguments of `signcast render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Folder holding COMMON/ and one folder per avatar (default: the built-in avatars/).
    #[arg(long)]
    pub avatar_dir: Option<PathBuf>,
    /// Avatar name (a folder of --avatar-dir).
    #[arg(long, default_value = "default")]
    pub avatar: String,
    /// COMMON config.xml (default: DIR/COMMON/config.xml).
    #[arg(long)]
    pub common: Option<PathBuf>,
    /// Output: .mp4, .png/.apng (animated PNG), .gif, .tar (PNG frames), or a folder/ of
    /// PNG frames. Written only when complete.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Frame size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Frames per second.
    #[arg(long, default_value_t = 25.0)]
    pub fps: f32,
    /// Camera preset: upper-body, face or full-body.
    #[arg(long, default_value = "upper-body")]
    pub camera: CameraPreset,
    /// Background: an sRGB colour as RRGGBB, or `transparent` (PNG formats).
    #[arg(long, value_parser = parse_background)]
    pub background: Option<Background>,
    /// Anti-aliasing samples: 1 or 4 (default: 4 up to 640x360, 1 above).
    #[arg(long)]
    pub msaa: Option<u32>,
    /// SiGML file (`-` for standard input).
    pub input: String,
}

pub fn run(args: RenderArgs) -> anyhow::Result<ExitCode> {
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 240.0) {
        anyhow::bail!(
            "--fps must be a positive number up to 240, got {}",
            args.fps
        );
    }
    let (avatar, rig, dir) = crate::avatars::load_for_synthesis(
        args.avatar_dir.as_deref(),
        &args.avatar,
        args.common.as_deref(),
    )?;

    let bytes = read_input(&args.input)?;
    let parsed = signcast_sigml::parse(&bytes);
    let mut failed = false;
    for d in parsed.diagnostics.iter().filter(|d| d.is_error()) {
        eprintln!("{}: {d}", args.input);
        failed = true;
    }
    let synth = signcast_synth::synthesize_with(&parsed.document, &rig, &Options { fps: args.fps });
    for f in &synth.failures {
        eprintln!(
            "{}: sign {} ({:?}) skipped: {}",
            args.input, f.index, f.gloss, f.message
        );
        failed = true;
    }
    if synth.clip.signs.is_empty() {
        anyhow::bail!(
            "{}: no sign could be animated; nothing rendered",
            args.input
        );
    }

    let glb = avatar
        .to_glb()
        .with_context(|| format!("exporting avatar {} for rendering", dir.display()))?;
    let model = RenderModel::from_glb(&glb).context("reading the avatar's glTF")?;
    let mut renderer = match Renderer::new(&RenderOptions::default()) {
        Ok(r) => r,
        Err(e) if e.is_no_gpu() => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
        Err(e) => return Err(e).context("starting the renderer"),
    };
    let (width, height) = args.size;
    let mut settings = RenderSettings::new(width, height, args.fps);
    settings.camera = Camera::Preset(args.camera);
    if let Some(bg) = args.background {
        settings.background = bg;
    }
    if let Some(m) = args.msaa {
        settings.msaa = m;
    }
    let stats = signcast_render::render_to_file(
        &mut renderer,
        &model,
        &synth.clip,
        &settings,
        &args.output,
        None,
    )
    .with_context(|| format!("rendering {}", args.output.display()))?;
    eprintln!(
        "wrote {} ({} signs, {:.2} s, {stats:?})",
        args.output.display(),
        synth.clip.signs.len(),
        synth.clip.duration
    );
    Ok(if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("size {s:?}: expected WIDTHxHEIGHT, e.g. 1280x720"))?;
    let dim = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|&n| (16..=8192).contains(&n))
            .ok_or_else(|| format!("size {s:?}: each side must be a whole number from 16 to 8192"))
    };
    Ok((dim(w)?, dim(h)?))
}

/// Checked by clap, so a bad colour is refused before any work (and without a GPU).
fn parse_background(s: &str) -> Result<Background, String> {
    if s.eq_ignore_ascii_case("transparent") {
        return Ok(Background::Transparent);
    }
    let hex = s.trim_start_matches('#');
    let channel = |i: usize| {
        hex.get(i..i + 2)
            .and_then(|h| u8::from_str_radix(h, 16).ok())
    };
    match (hex.len(), channel(0), channel(2), channel(4)) {
        (6, Some(r), Some(g), Some(b)) => Ok(Background::Colour([r, g, b])),
        _ => Err(format!("{s:?}: expected RRGGBB (hex) or transparent")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_backgrounds_parse_or_say_why_not() {
        assert_eq!(parse_size("1280x720"), Ok((1280, 720)));
        assert!(parse_size("1280").unwrap_err().contains("WIDTHxHEIGHT"));
        assert!(parse_size("0x720").unwrap_err().contains("16 to 8192"));
        assert!(matches!(
            parse_background("#ff8000").unwrap(),
            Background::Colour([255, 128, 0])
        ));
        assert!(matches!(
            parse_background("transparent").unwrap(),
            Background::Transparent
        ));
        assert!(parse_background("red").is_err());
    }
}
