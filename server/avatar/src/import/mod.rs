//! Import of a humanoid glTF 2.0 binary (skin, morph targets, texture) as a signing avatar:
//! the avatardef model, asd.xml with automatically placed feature sites, a minimal
//! config.xml and a nonmanuals.xml for the morphs it has.
//!
//! Steps: [`source`] reads the glb and poses every skinned primitive at rest; [`rig`] maps
//! the bones to ARP names ([`mapping`]: VRM 0/1, Mixamo, MakeHuman) and builds bone frames in
//! the CAS convention; [`meshbuild`] writes per-link bone-local offsets so that the ARP
//! skinning formula gives back the glb's rest positions; [`sites`] casts rays onto that rest
//! surface; [`files`] and [`morphs`] write the XML.
//!
//! ```
//! use signcast_avatar::import::{self, ImportError, ImportOptions};
//! // Anything that is not a glb is refused with a reason.
//! let err = import::from_glb(b"not a glb", &ImportOptions::default()).unwrap_err();
//! assert!(matches!(err, ImportError::Gltf(_)));
//! ```

pub mod files;
pub mod mapping;
pub mod meshbuild;
pub mod morphs;
pub mod rig;
pub mod sites;
pub mod source;

use std::path::Path;

use glam::Vec3;

pub use mapping::Mapping;

use crate::avatardef::{self, AvatarDef};

/// Import settings.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportOptions {
    /// Avatar name (asd `avatar@name` is `arp-NAME`; the texture is `NAME.png`).
    pub name: String,
    /// Bone-name convention; `None` picks the one that finds the most bones.
    pub mapping: Option<Mapping>,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            name: "avatar".into(),
            mapping: None,
        }
    }
}

/// Why an import failed.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// Not a readable glTF.
    #[error("not a readable glTF 2.0 file: {0}")]
    Gltf(String),
    /// Readable but inconsistent data.
    #[error("malformed glTF data: {0}")]
    Malformed(String),
    /// Required bones not found.
    #[error("required bones missing ({mapping} names): {bones}")]
    MissingBones {
        /// The mapping that found the most.
        mapping: &'static str,
        /// ARP name (source name) of each missing bone.
        bones: String,
    },
    /// Too big for the avatardef format.
    #[error("too large: {0}")]
    TooLarge(String),
    /// Writing the folder failed.
    #[error("{path}: {error}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        error: std::io::Error,
    },
}

/// What the import produced, ready to be written as a folder.
#[derive(Debug, Clone)]
pub struct ImportedAvatar {
    /// Avatar name.
    pub name: String,
    /// The avatardef model.
    pub def: AvatarDef,
    /// asd.xml text.
    pub asd_xml: String,
    /// config.xml text.
    pub config_xml: String,
    /// nonmanuals.xml text.
    pub nonmanuals_xml: String,
    /// Texture file name and PNG bytes.
    pub texture: (String, Vec<u8>),
    /// What was done.
    pub report: ImportReport,
}

/// A summary of the import.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportReport {
    /// The bone-name convention used.
    pub mapping: Mapping,
    /// Bones in the ARP skeleton.
    pub bones: usize,
    /// Feature sites placed.
    pub sites: usize,
    /// Morphs kept: (ARP name, source name).
    pub morphs: Vec<(String, String)>,
    /// Source morph targets with no ARP name.
    pub dropped_morphs: Vec<String>,
    /// nonmanuals.xml entries written.
    pub nonmanual_entries: usize,
    /// Other notes (skipped meshes, generated texture).
    pub warnings: Vec<String>,
}

/// A plain light-grey 1024×1024 PNG, for sources without an embedded PNG texture.
fn plain_texture() -> Vec<u8> {
    let side = 1024u32;
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, side, side);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let data = vec![200u8; (side * side * 3) as usize];
        // Encoding into a Vec cannot fail for a valid size.
        if let Ok(mut w) = enc.write_header() {
            let _ = w.write_image_data(&data);
        }
    }
    out
}

/// Imports a glb.
pub fn from_glb(bytes: &[u8], options: &ImportOptions) -> Result<ImportedAvatar, ImportError> {
    let src = source::read(bytes)?;
    let mut warnings = src.warnings.clone();
    let (mapping, found) = rig::choose(&src, options.mapping)?;
    // Top of the head: the highest rest point within 15 cm of the head joint, horizontally.
    let head_pos = found
        .get("HEAD")
        .and_then(|&i| src.nodes.get(i))
        .map(|n| n.world.w_axis.truncate());
    let head_top = head_pos.and_then(|h| {
        src.primitives
            .iter()
            .flat_map(|p| p.positions.iter())
            .filter(|p| {
                let d = **p - h;
                d.x * d.x + d.z * d.z < 0.15 * 0.15 && d.y > 0.0
            })
            .copied()
            .max_by(|a, b| a.y.total_cmp(&b.y))
    });
    let rig = rig::build(&src, mapping, &found, head_top)?;
    let texture_file = format!("{}.png", options.name);
    let built = meshbuild::build(&src, &rig, &texture_file, morphs::arp_name)?;
    let sites = sites::compute(&rig, &built.surface);
    let asd = files::asd(&options.name, &built.def, &rig, &sites);
    let config = files::config(&rig, &sites);
    let mesh_morphs: Vec<String> = built.morphs.iter().map(|(a, _)| a.clone()).collect();
    let (nm, nonmanual_entries) = morphs::nonmanuals(&mesh_morphs);
    let png = match src.texture_png {
        Some(p) => p,
        None => {
            warnings.push("no embedded PNG texture: a plain grey one is written".into());
            plain_texture()
        }
    };
    Ok(ImportedAvatar {
        name: options.name.clone(),
        report: ImportReport {
            mapping,
            bones: built.def.skeleton.len(),
            sites: sites.len(),
            morphs: built.morphs.clone(),
            dropped_morphs: built.dropped_morphs.clone(),
            nonmanual_entries,
            warnings,
        },
        def: built.def,
        asd_xml: asd.to_xml_document(),
        config_xml: config.to_xml_document(),
        nonmanuals_xml: nm.to_xml_document(),
        texture: (texture_file, png),
    })
}

/// Writes the avatar folder atomically: everything goes into a temporary sibling folder,
/// which then replaces `out` with one rename (an existing `out` is moved aside first and
/// removed after).
pub fn write_folder(avatar: &ImportedAvatar, out: &Path) -> Result<(), ImportError> {
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |error| ImportError::Io { path, error }
    };
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(io(parent))?;
    let base = out
        .file_name()
        .map_or_else(|| "avatar".into(), |n| n.to_string_lossy().into_owned());
    let tmp = parent.join(format!(".{base}.import-{}", std::process::id()));
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).map_err(io(&tmp))?;
    }
    std::fs::create_dir(&tmp).map_err(io(&tmp))?;
    let files: [(&str, &[u8]); 5] = [
        ("avatardef.jarp", &avatardef::write(&avatar.def)),
        ("asd.xml", avatar.asd_xml.as_bytes()),
        ("config.xml", avatar.config_xml.as_bytes()),
        ("nonmanuals.xml", avatar.nonmanuals_xml.as_bytes()),
        (avatar.texture.0.as_str(), &avatar.texture.1),
    ];
    for (name, data) in files {
        let p = tmp.join(name);
        std::fs::write(&p, data).map_err(io(&p))?;
    }
    let old = parent.join(format!(".{base}.old-{}", std::process::id()));
    if out.exists() {
        std::fs::rename(out, &old).map_err(io(out))?;
    }
    std::fs::rename(&tmp, out).map_err(io(out))?;
    if old.exists() {
        std::fs::remove_dir_all(&old).map_err(io(&old))?;
    }
    Ok(())
}

/// World position (metres, relative to ROOT) of every vertex of an avatardef in its rest
/// pose — what the importer's rest surface should skin back to.
pub fn rest_points(def: &AvatarDef) -> Vec<Vec3> {
    crate::skinning::rest_pose(def, 0)
        .map(|s| {
            s.positions
                .into_iter()
                .map(|p| p / meshbuild::UNITS_PER_METRE)
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn avatar(asd: &str) -> ImportedAvatar {
        ImportedAvatar {
            name: "t".into(),
            def: AvatarDef::default(),
            asd_xml: asd.into(),
            config_xml: "<config/>".into(),
            nonmanuals_xml: "<nonmanuals/>".into(),
            texture: ("t.png".into(), plain_texture()),
            report: ImportReport {
                mapping: Mapping::Arp,
                bones: 0,
                sites: 0,
                morphs: Vec::new(),
                dropped_morphs: Vec::new(),
                nonmanual_entries: 0,
                warnings: Vec::new(),
            },
        }
    }

    #[test]
    fn folder_is_replaced_whole_and_no_temporary_is_left() {
        let root =
            std::env::temp_dir().join(format!("signcast-import-unit-{}", std::process::id()));
        let out = root.join("t");
        write_folder(&avatar("<first/>"), &out).unwrap();
        std::fs::write(out.join("stale.txt"), "x").unwrap();
        write_folder(&avatar("<second/>"), &out).unwrap();
        assert_eq!(
            std::fs::read_to_string(out.join("asd.xml")).unwrap(),
            "<second/>"
        );
        assert!(
            !out.join("stale.txt").exists(),
            "the old folder is replaced, not merged"
        );
        let png = std::fs::read(out.join("t.png")).unwrap();
        assert_eq!(
            crate::texture::png_size("t.png", &png).unwrap(),
            (1024, 1024)
        );
        let left: Vec<_> = std::fs::read_dir(&root).unwrap().collect();
        assert_eq!(left.len(), 1, "only the avatar folder remains");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
