//! `signcast animate`: SiGML (gestural or HNS) in, CAS JSON out, on one avatar.
//!
//! ```text
//! signcast animate --avatar-dir ../shared/reference/avatars --avatar anna sign.sigml > sign.cas.json
//! signcast animate --avatar-dir DIR --avatar anna --corpus-out /tmp/out corpus/gsigml/*.sigml
//! ```

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use signcast_synth::{Options, Synthesis};

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Animgen's CAS JSON.
    Cas,
    /// Synthesize and sample every frame, then discard it (for timing).
    Null,
    /// The avatar as glTF binary with the clip as an animation (rotation and weight channels).
    Gltf,
    /// Biovision hierarchy: the skeleton and one frame of Euler angles per clip frame.
    Bvh,
    /// WebVTT captions of the sign timeline (one cue per gloss).
    Vtt,
}

impl Format {
    /// File name ending of the format in corpus mode.
    fn extension(self) -> &'static str {
        match self {
            Format::Cas | Format::Null => "cas.json",
            Format::Gltf => "glb",
            Format::Bvh => "bvh",
            Format::Vtt => "vtt",
        }
    }
}

/// Arguments of `signcast animate`.
#[derive(Debug, clap::Args)]
pub struct AnimateArgs {
    /// Folder holding COMMON/ and one folder per avatar (default: the built-in avatars/).
    #[arg(long)]
    pub avatar_dir: Option<PathBuf>,
    /// Avatar name (a folder of --avatar-dir).
    #[arg(long, default_value = "default")]
    pub avatar: String,
    /// Frames per second of the output.
    #[arg(long, default_value_t = 25.0)]
    pub fps: f32,
    /// COMMON config.xml (default: DIR/COMMON/config.xml).
    #[arg(long)]
    pub common: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Cas)]
    pub format: Format,
    /// Corpus mode: write OUT/NAME.cas.json (.glb, .bvh, .vtt) for every input NAME.sigml.
    #[arg(long)]
    pub corpus_out: Option<PathBuf>,
    /// SiGML files (`-` for standard input).
    #[arg(required = true)]
    pub inputs: Vec<String>,
}

pub fn run(args: AnimateArgs) -> anyhow::Result<ExitCode> {
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 1000.0) {
        anyhow::bail!(
            "--fps must be a positive number up to 1000, got {}",
            args.fps
        );
    }
    let (avatar, rig, dir) = crate::avatars::load_for_synthesis(
        args.avatar_dir.as_deref(),
        &args.avatar,
        args.common.as_deref(),
    )?;
    let options = Options { fps: args.fps };
    let mut any_failed = false;
    if let Some(out_dir) = &args.corpus_out {
        std::fs::create_dir_all(out_dir)
            .with_context(|| format!("creating {}", out_dir.display()))?;
    } else if args.inputs.len() > 1 && args.format != Format::Null {
        anyhow::bail!("several inputs need --corpus-out DIR (or --format null)");
    }
    let stdout = std::io::stdout();
    // The glTF output carries the avatar itself: export it once.
    let glb = match args.format {
        Format::Gltf => Some(
            avatar
                .to_glb()
                .with_context(|| format!("exporting avatar {}", dir.display()))?,
        ),
        _ => None,
    };
    let parents = avatar.asd.parents();
    for input in &args.inputs {
        let bytes = read_input(input)?;
        let parsed = signcast_sigml::parse(&bytes);
        for d in &parsed.diagnostics {
            if d.is_error() {
                eprintln!("{input}: {d}");
                any_failed = true;
            }
        }
        let synth = signcast_synth::synthesize_with(&parsed.document, &rig, &options);
        report_failures(input, &parsed.document, &synth, &mut any_failed);
        match (args.format, &args.corpus_out) {
            (Format::Null, _) => {
                let mut pose = signcast_clip::Pose::default();
                let mut frames = synth.clip.frames(args.fps);
                let mut n = 0usize;
                while frames.next_into(&mut pose).is_some() {
                    n += 1;
                }
                std::hint::black_box((n, &pose));
            }
            (Format::Gltf | Format::Bvh | Format::Vtt, out_dir) => {
                let bytes = match args.format {
                    Format::Bvh => signcast_export::to_bvh(&synth.clip, &parents, args.fps)
                        .with_context(|| format!("{input}: writing BVH"))?
                        .into_bytes(),
                    Format::Vtt => signcast_export::to_vtt(&synth.clip).into_bytes(),
                    _ => signcast_export::to_gltf_with_animation(
                        glb.as_deref().unwrap_or_default(),
                        &synth.clip,
                        args.fps,
                    )
                    .with_context(|| format!("{input}: writing glTF"))?,
                };
                match out_dir {
                    Some(out_dir) => {
                        let path =
                            out_dir.join(format!("{}.{}", stem(input), args.format.extension()));
                        std::fs::write(&path, &bytes)
                            .with_context(|| format!("writing {}", path.display()))?;
                    }
                    None => stdout
                        .lock()
                        .write_all(&bytes)
                        .and_then(|()| stdout.lock().flush())
                        .context("writing to standard output")?,
                }
            }
            (Format::Cas, Some(out_dir)) => {
                let path = out_dir.join(format!("{}.cas.json", stem(input)));
                let file = std::fs::File::create(&path)
                    .with_context(|| format!("creating {}", path.display()))?;
                let mut w = std::io::BufWriter::new(file);
                signcast_clip::cas::write(&synth.clip, args.fps, &mut w)
                    .and_then(|()| w.flush())
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            (Format::Cas, None) => {
                let mut w = std::io::BufWriter::new(stdout.lock());
                signcast_clip::cas::write(&synth.clip, args.fps, &mut w)
                    .and_then(|()| w.flush())
                    .context("writing CAS to standard output")?;
            }
        }
    }
    Ok(if any_failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn report_failures(
    input: &str,
    doc: &signcast_sigml::Document,
    synth: &Synthesis,
    any_failed: &mut bool,
) {
    for f in &synth.failures {
        let index = doc
            .signs
            .get(f.index)
            .map_or(f.index, |s| s.source.sign_index);
        eprintln!(
            "{input}: sign {index} ({:?}) skipped: {}",
            f.gloss, f.message
        );
        *any_failed = true;
    }
    // Performed in part: said, but not a failure.
    for w in &synth.warnings {
        eprintln!("{input}: warning: {w}");
    }
}

pub(crate) fn read_input(input: &str) -> anyhow::Result<Vec<u8>> {
    if input == "-" {
        let mut buf = Vec::new();
        std::io::stdin()
            .read_to_end(&mut buf)
            .context("reading standard input")?;
        return Ok(buf);
    }
    std::fs::read(input).with_context(|| format!("reading {input}"))
}

/// `dir/NAME.sigml` → `NAME`.
fn stem(input: &str) -> String {
    if input == "-" {
        return "stdin".into();
    }
    let name = Path::new(input)
        .file_name()
        .map_or_else(|| input.to_string(), |n| n.to_string_lossy().into_owned());
    name.strip_suffix(".sigml")
        .map_or_else(|| name.clone(), str::to_string)
}
