//! `signcast avatar import IN.glb --out DIR`: a humanoid glTF becomes a signing avatar folder.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use signcast_avatar::import::{self, ImportOptions, Mapping};

/// Which bone-name table to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MappingArg {
    /// VRM humanoid (0.x or 1.0, whichever fits better).
    Vrm,
    /// Mixamo (`mixamorig:LeftForeArm`).
    Mixamo,
    /// MakeHuman / MPFB default rig.
    Makehuman,
    /// Nodes named by ARP 4-character codes (a JASigning avatar exported to glb).
    Arp,
    /// The table that finds the most bones.
    Auto,
}

/// `avatar import` arguments.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// Input glTF 2.0 binary (.glb) with a skin, morph targets and a PNG texture.
    input: PathBuf,
    /// Output avatar folder (replaced atomically).
    #[arg(long)]
    out: PathBuf,
    /// Avatar name (default: the output folder's name).
    #[arg(long)]
    name: Option<String>,
    /// Bone-name convention of the input.
    #[arg(long, value_enum, default_value = "auto")]
    mapping: MappingArg,
}

/// Runs the import.
pub fn run(args: ImportArgs) -> anyhow::Result<ExitCode> {
    let bytes =
        std::fs::read(&args.input).with_context(|| format!("reading {}", args.input.display()))?;
    let name = args.name.clone().unwrap_or_else(|| {
        args.out
            .file_name()
            .map_or_else(|| "avatar".into(), |n| n.to_string_lossy().into_owned())
    });
    let tries: Vec<Option<Mapping>> = match args.mapping {
        MappingArg::Auto => vec![None],
        MappingArg::Makehuman => vec![Some(Mapping::MakeHuman)],
        MappingArg::Mixamo => vec![Some(Mapping::Mixamo)],
        MappingArg::Arp => vec![Some(Mapping::Arp)],
        MappingArg::Vrm => vec![Some(Mapping::Vrm1), Some(Mapping::Vrm0)],
    };
    let mut last_err = None;
    let mut imported = None;
    for mapping in tries {
        let opts = ImportOptions {
            name: name.clone(),
            mapping,
        };
        match import::from_glb(&bytes, &opts) {
            Ok(a) => {
                imported = Some(a);
                break;
            }
            Err(e) => last_err = Some(e),
        }
    }
    let avatar = match (imported, last_err) {
        (Some(a), _) => a,
        (None, Some(e)) => {
            return Err(e).with_context(|| format!("importing {}", args.input.display()));
        }
        (None, None) => anyhow::bail!("no mapping to try"),
    };
    import::write_folder(&avatar, &args.out)?;
    let r = &avatar.report;
    eprintln!(
        "wrote {}: {} bones ({} names), {} sites, {} morphs, {} nonmanual entries",
        args.out.display(),
        r.bones,
        r.mapping.name(),
        r.sites,
        r.morphs.len(),
        r.nonmanual_entries
    );
    if !r.dropped_morphs.is_empty() {
        eprintln!(
            "{} morph targets left out (no ARP name, or an ARP-named target of the same meaning won): {}",
            r.dropped_morphs.len(),
            r.dropped_morphs.join(" ")
        );
    }
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    Ok(ExitCode::SUCCESS)
}
