//! `signcast avatar …`: inspect, validate, write back and export JASigning ARP avatars.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use serde_json::json;
use signcast_avatar::avatar::Avatar;
use signcast_avatar::avatardef;
use signcast_avatar::validate::{self, Severity};

/// The avatar subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum AvatarCommand {
    /// Print an avatar's counts: mesh, bones, links, morphs, texture, sites.
    Inspect {
        /// Avatar folder (avatardef.jarp, asd.xml, config.xml, nonmanuals.xml, texture).
        dir: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        common: CommonArg,
    },
    /// Check an avatar against the signing-avatar requirements (exit 1 when there are errors).
    Validate {
        /// Avatar folder.
        dir: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        common: CommonArg,
    },
    /// Write the avatardef binary back out (version 3.1).
    WriteArp {
        /// Avatar folder.
        dir: PathBuf,
        /// Output file.
        out: PathBuf,
        #[command(flatten)]
        common: CommonArg,
    },
    /// Export the skinned mesh, morphs and texture as glTF 2.0 binary (.glb).
    ExportGltf {
        /// Avatar folder.
        dir: PathBuf,
        /// Output .glb file.
        out: PathBuf,
        #[command(flatten)]
        common: CommonArg,
    },
    /// Turn a humanoid glTF (.glb) into a signing avatar folder.
    Import(crate::avatar_import_cmd::ImportArgs),
}

/// `--common FILE`.
#[derive(Debug, clap::Args)]
pub struct CommonArg {
    /// COMMON config.xml to merge under the avatar's (default: DIR/../COMMON/config.xml).
    #[arg(long, value_name = "FILE")]
    common: Option<PathBuf>,
}

/// Runs one avatar subcommand.
pub fn run(cmd: AvatarCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        AvatarCommand::Inspect { dir, json, common } => {
            let avatar = load(&dir, &common)?;
            let info = inspect(&avatar);
            if json {
                println!("{}", serde_json::to_string_pretty(&info)?);
            } else {
                print_inspect(&info);
            }
            Ok(ExitCode::SUCCESS)
        }
        AvatarCommand::Validate { dir, json, common } => {
            let avatar = load(&dir, &common)?;
            let report = validate::validate(&avatar);
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                for f in &report.findings {
                    let tag = match f.severity {
                        Severity::Error => "error",
                        Severity::Warning => "warning",
                    };
                    println!("{tag}[{}]: {} (count {})", f.code, f.message, f.count);
                }
                println!(
                    "{}: {} errors, {} warnings",
                    report.avatar, report.errors, report.warnings
                );
            }
            Ok(if report.has_errors() {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            })
        }
        AvatarCommand::WriteArp { dir, out, common } => {
            let avatar = load(&dir, &common)?;
            let bytes = avatardef::write(&avatar.def);
            write_atomically(&out, &bytes)?;
            eprintln!("wrote {} ({} bytes)", out.display(), bytes.len());
            Ok(ExitCode::SUCCESS)
        }
        AvatarCommand::ExportGltf { dir, out, common } => {
            let avatar = load(&dir, &common)?;
            let glb = avatar
                .to_glb()
                .with_context(|| format!("exporting {}", dir.display()))?;
            write_atomically(&out, &glb)?;
            eprintln!("wrote {} ({} bytes)", out.display(), glb.len());
            Ok(ExitCode::SUCCESS)
        }
        AvatarCommand::Import(args) => crate::avatar_import_cmd::run(args),
    }
}

fn load(dir: &Path, common: &CommonArg) -> anyhow::Result<Avatar> {
    Avatar::load(dir, common.common.as_deref())
        .with_context(|| format!("loading avatar {}", dir.display()))
}

/// The counts `inspect` prints.
fn inspect(avatar: &Avatar) -> serde_json::Value {
    let stats = avatar.def.main_mesh().map(|m| m.stats());
    let bone_names: Vec<String> = avatar.def.skeleton.iter().map(|b| b.name.name()).collect();
    let morph_names = avatar.mesh_morph_names();
    let parts: Vec<serde_json::Value> = avatar
        .def
        .main_mesh()
        .map(|m| m.parts())
        .unwrap_or_default()
        .iter()
        .map(|p| {
            json!({
                "first_vertex": p.first_vertex,
                "last_vertex": p.last_vertex,
                "vertices": p.vertex_count,
                "triangles": p.triangle_count,
                "contiguous": p.contiguous,
                "bones": p.bones,
            })
        })
        .collect();
    json!({
        "name": avatar.name,
        "version": avatar.def.version,
        "asd_version": avatar.asd.version,
        // Through the decimal text, so that 0.04445039 does not print as 0.044450391083955765.
        "scale": avatar.asd.scale.to_string().parse::<f64>().unwrap_or(f64::NAN),
        "meshes": avatar.def.meshes.len(),
        "vertices": stats.as_ref().map_or(0, |s| s.vertices),
        "duplicates": stats.as_ref().map_or(0, |s| s.duplicates),
        "triangles": stats.as_ref().map_or(0, |s| s.triangles),
        "parts": stats.as_ref().map_or(0, |s| s.parts),
        "part_list": parts,
        "bones": bone_names.len(),
        "bone_names": bone_names,
        "joints": avatar.asd.joints.len(),
        "max_links": stats.as_ref().map_or(0, |s| s.max_links),
        "link_histogram": stats.as_ref().map(|s| s.link_histogram.clone()).unwrap_or_default(),
        "morphs": morph_names.len(),
        "morph_names": morph_names,
        "cas_morphs": avatar.cas_morph_ids(),
        "texture": {
            "file": avatar.texture.file_name,
            "width": avatar.texture.width,
            "height": avatar.texture.height,
        },
        "sites": avatar.asd.sites.len(),
        "nonmanual_entries": avatar.nonmanuals.entries.len(),
        "idle_frames": avatar.def.ambient.frames.len(),
    })
}

fn print_inspect(v: &serde_json::Value) {
    let s = |k: &str| match &v[k] {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    let list = |k: &str| {
        v[k].as_array()
            .map(|a| {
                a.iter()
                    .map(|x| x.as_str().map_or_else(|| x.to_string(), str::to_string))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .unwrap_or_default()
    };
    println!(
        "avatar     {} (avatardef version {}, asd scale {})",
        s("name"),
        s("version"),
        s("scale")
    );
    println!(
        "mesh       {} vertices (+{} seam duplicates), {} triangles, {} parts",
        s("vertices"),
        s("duplicates"),
        s("triangles"),
        s("parts")
    );
    println!("bones      {}: {}", s("bones"), list("bone_names"));
    println!("joints     {} in asd.xml", s("joints"));
    println!(
        "links      max {}, histogram {}",
        s("max_links"),
        v["link_histogram"]
    );
    println!("morphs     {}: {}", s("morphs"), list("morph_names"));
    println!(
        "texture    {} {}x{}",
        v["texture"]["file"].as_str().unwrap_or_default(),
        v["texture"]["width"],
        v["texture"]["height"]
    );
    println!("sites      {}", s("sites"));
    println!("nonmanuals {} entries", s("nonmanual_entries"));
}

/// Writes through a temporary file in the same folder and renames it over `path`, so that an
/// error never leaves a partial file behind.
fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .with_context(|| format!("{}: not a file path", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e).with_context(|| format!("writing {}", path.display()));
    }
    Ok(())
}
