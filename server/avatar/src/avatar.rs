//! The [`Avatar`]: everything one avatar folder holds, loaded once and then shared read-only
//! (as `Arc<Avatar>`) by synthesis and the service.

use std::path::{Path, PathBuf};

use glam::Vec3;

use crate::asd::{Asd, AsdError, Site};
use crate::avatardef::{self, AvatarDef, FourCC, ReadError};
use crate::config::{self, Config, ConfigError};
use crate::nonmanuals::{Nonmanuals, NonmanualsError};
use crate::texture::{self, Texture, TextureError};
use crate::xml::{self, XmlError};

/// File names of the avatardef binary, in the order they are tried.
pub const AVATARDEF_FILES: [&str; 2] = ["avatardef.jarp", "avatardef.arp"];

/// A loaded ARP avatar. Never mutated after loading.
#[derive(Debug, Clone)]
pub struct Avatar {
    /// The folder name (e.g. `anna`).
    pub name: String,
    /// The avatardef binary: mesh, skin, bind skeleton, idle animation, texture reference.
    pub def: AvatarDef,
    /// asd.xml: joints, reference pose, scale, feature sites.
    pub asd: Asd,
    /// config.xml merged over COMMON's.
    pub config: Config,
    /// nonmanuals.xml.
    pub nonmanuals: Nonmanuals,
    /// The texture the avatardef names.
    pub texture: Texture,
}

/// Why an avatar folder could not be loaded. Every variant names the file, and its message
/// includes the cause (which is therefore not also reported as `Error::source`, so that error
/// chain printers do not repeat it).
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// A file could not be read.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        error: std::io::Error,
    },
    /// Neither `avatardef.jarp` nor `avatardef.arp` is in the folder.
    #[error("{}: no avatardef.jarp or avatardef.arp in this folder", dir.display())]
    NoAvatarDef {
        /// The avatar folder.
        dir: PathBuf,
    },
    /// The avatardef binary is short, truncated or corrupt.
    #[error("{}: {error}", path.display())]
    AvatarDef {
        /// The file.
        path: PathBuf,
        /// Section and byte offset.
        error: ReadError,
    },
    /// asd.xml is malformed or incomplete.
    #[error("{}: {error}", path.display())]
    Asd {
        /// The file.
        path: PathBuf,
        /// Line, column and element.
        error: AsdError,
    },
    /// One of the two config files is not well-formed XML.
    #[error("{}: {error}", path.display())]
    ConfigXml {
        /// The file (the avatar's config.xml or COMMON's).
        path: PathBuf,
        /// Line and column.
        error: XmlError,
    },
    /// The merged config lacks a value synthesis needs, or has a bad one.
    #[error("{} (merged over {}): {error}", path.display(), common.display())]
    Config {
        /// The avatar's config.xml.
        path: PathBuf,
        /// COMMON's config.xml.
        common: PathBuf,
        /// The element/attribute path.
        error: ConfigError,
    },
    /// nonmanuals.xml is malformed or has a bad definition.
    #[error("{}: {error}", path.display())]
    Nonmanuals {
        /// The file.
        path: PathBuf,
        /// Line, column and entry.
        error: NonmanualsError,
    },
    /// The texture is missing or not a PNG.
    #[error("{}: {error}", dir.display())]
    Texture {
        /// The avatar folder.
        dir: PathBuf,
        /// Which texture and why.
        error: TextureError,
    },
}

/// Reads an XML file as text: UTF-8 (a byte-order mark is dropped), or, when the bytes are
/// not UTF-8, ISO-8859-1 (the encoding of the older JASigning tools).
fn read_text(path: &Path) -> Result<String, LoadError> {
    let bytes = std::fs::read(path).map_err(|error| LoadError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    Ok(decode_text(bytes))
}

fn decode_text(bytes: Vec<u8>) -> String {
    match String::from_utf8(bytes) {
        Ok(mut s) => {
            if s.starts_with('\u{feff}') {
                s.drain(..'\u{feff}'.len_utf8());
            }
            s
        }
        Err(e) => e.into_bytes().into_iter().map(char::from).collect(),
    }
}

impl Avatar {
    /// Loads an avatar folder: the avatardef binary, asd.xml, config.xml (merged over
    /// `common`, by default `DIR/../COMMON/config.xml`), nonmanuals.xml and the texture.
    pub fn load(dir: &Path, common: Option<&Path>) -> Result<Avatar, LoadError> {
        let common_path = common.map_or_else(|| default_common(dir), Path::to_path_buf);
        let def_path = AVATARDEF_FILES
            .iter()
            .map(|f| dir.join(f))
            .find(|p| p.is_file())
            .ok_or_else(|| LoadError::NoAvatarDef {
                dir: dir.to_path_buf(),
            })?;
        let bytes = std::fs::read(&def_path).map_err(|error| LoadError::Io {
            path: def_path.clone(),
            error,
        })?;
        let def = avatardef::read(&bytes).map_err(|error| LoadError::AvatarDef {
            path: def_path,
            error,
        })?;

        let asd_path = dir.join("asd.xml");
        let asd = Asd::parse(&read_text(&asd_path)?).map_err(|error| LoadError::Asd {
            path: asd_path,
            error,
        })?;

        let config_path = dir.join("config.xml");
        let parse_xml = |path: &Path| -> Result<xml::Element, LoadError> {
            xml::parse(&read_text(path)?).map_err(|error| LoadError::ConfigXml {
                path: path.to_path_buf(),
                error,
            })
        };
        let own = parse_xml(&config_path)?;
        let shared = parse_xml(&common_path)?;
        let config_err = |error: ConfigError| LoadError::Config {
            path: config_path.clone(),
            common: common_path.clone(),
            error,
        };
        for root in [&own, &shared] {
            if root.name != "config" {
                return Err(config_err(ConfigError::NotConfig(root.name.clone())));
            }
        }
        let config = Config::from_tree(config::merge(own, shared)).map_err(config_err)?;

        let nm_path = dir.join("nonmanuals.xml");
        let nonmanuals =
            Nonmanuals::parse(&read_text(&nm_path)?).map_err(|error| LoadError::Nonmanuals {
                path: nm_path,
                error,
            })?;

        let texture = texture::load(dir, &def.texture).map_err(|error| LoadError::Texture {
            dir: dir.to_path_buf(),
            error,
        })?;

        Ok(Avatar {
            name: folder_name(dir)
                .unwrap_or_else(|| asd.name.trim_start_matches("arp-").to_string()),
            def,
            asd,
            config,
            nonmanuals,
            texture,
        })
    }

    /// Index of a bone in the avatardef skeleton (the renderer's bone order).
    pub fn bone_index(&self, name: &str) -> Option<usize> {
        self.def.bone_index(FourCC::from_name(name))
    }

    /// Index of a joint in asd.xml (the CAS frame order).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.asd.joint_index(name)
    }

    /// A feature site by name.
    pub fn site(&self, name: &str) -> Option<&Site> {
        self.asd.site(name)
    }

    /// World position in metres of a site in asd.xml's reference pose.
    pub fn site_rest_position(&self, name: &str) -> Option<Vec3> {
        let site = self.asd.site(name)?;
        self.asd.site_world_position(&self.asd.rest_world(), site)
    }

    /// asd `skeleton@scale`: file units × scale = metres.
    pub fn scale(&self) -> f32 {
        self.asd.scale
    }

    /// Names of the mesh's morph targets, in file order.
    pub fn mesh_morph_names(&self) -> Vec<&str> {
        self.def
            .main_mesh()
            .map(|m| m.morphs.iter().map(|t| t.name.as_str()).collect())
            .unwrap_or_default()
    }

    /// The CAS morph channel ids (§3.2 of avatar-files.md): the non-pseudomorph names of
    /// nonmanuals.xml in order of first appearance, cut to 4 characters.
    pub fn cas_morph_ids(&self) -> Vec<String> {
        self.nonmanuals.cas_morph_ids()
    }

    /// The avatar as a glTF binary in metres (asd's skeleton scale), texture embedded: what
    /// clients and the renderer load (see [`crate::gltf_export`] for the rig contract).
    pub fn to_glb(&self) -> Result<Vec<u8>, crate::gltf_export::ExportError> {
        let opts = crate::gltf_export::ExportOptions {
            metres_per_unit: Some(self.asd.scale),
            name: self.name.clone(),
        };
        crate::gltf_export::to_glb(&self.def, Some(&self.texture.png), &opts)
    }
}

/// `DIR/../COMMON/config.xml`.
pub fn default_common(dir: &Path) -> PathBuf {
    dir.join("..").join("COMMON").join("config.xml")
}

fn folder_name(dir: &Path) -> Option<String> {
    let resolved = dir.canonicalize().ok()?;
    resolved
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::avatardef::Bone;
    use glam::Quat;

    fn png(width: u32, height: u32) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, width, height);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().unwrap();
            w.write_image_data(&vec![200u8; (width * height * 4) as usize])
                .unwrap();
        }
        out
    }

    /// `<tmp>/<tag>/av` (a minimal avatar) and `<tmp>/<tag>/COMMON/config.xml`.
    fn folder(tag: &str) -> PathBuf {
        let root =
            std::env::temp_dir().join(format!("signcast-avatar-load-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let dir = root.join("av");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::create_dir_all(root.join("COMMON")).unwrap();
        std::fs::write(
            root.join("COMMON/config.xml"),
            crate::config::tests::common_text(),
        )
        .unwrap();
        let mut def = AvatarDef::default();
        def.skeleton.push(Bone {
            name: FourCC::from_name("ROOT"),
            parent: FourCC::NONE,
            translation: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            inv_init_rot_x: Quat::IDENTITY,
            length: 0.0,
        });
        def.texture.file_name = "skin.png".into();
        def.texture.flags[crate::avatardef::TextureRef::FLAG_PNG] = true;
        std::fs::write(dir.join("avatardef.jarp"), avatardef::write(&def)).unwrap();
        std::fs::write(dir.join("skin.png"), png(4, 4)).unwrap();
        std::fs::write(
            dir.join("asd.xml"),
            "<avatarStaticData><avatar name=\"arp-x\"><skeleton scale=\"0.05\">\n<joint name=\"ROOT\" position=\"0 0 0\" rotation=\"0 0 0 1\"><feature name=\"T-CC\" position=\"1 2 3\"/></joint>\n</skeleton></avatar></avatarStaticData>",
        )
        .unwrap();
        std::fs::write(
            dir.join("config.xml"),
            "<config><signingspace nearbelly=\"0.3\"/></config>",
        )
        .unwrap();
        std::fs::write(
            dir.join("nonmanuals.xml"),
            "<nonmanuals><mouth_gesture sigmlName=\"J01\"><morph name=\"jawdrop\" timing=\"m t - m t\"/></mouth_gesture></nonmanuals>",
        )
        .unwrap();
        dir
    }

    #[test]
    fn loads_a_folder_built_in_code() {
        let dir = folder("ok");
        let av = Avatar::load(&dir, None).unwrap();
        assert_eq!(av.name, "av");
        assert_eq!(av.scale(), 0.05);
        assert_eq!(av.bone_index("ROOT"), Some(0));
        assert_eq!(av.joint_index("ROOT"), Some(0));
        assert_eq!(av.site("T-CC").unwrap().position, Vec3::new(1.0, 2.0, 3.0));
        let cc = av.site_rest_position("T-CC").unwrap();
        assert!((cc - Vec3::new(0.05, 0.1, 0.15)).length() < 1e-6, "{cc}");
        assert_eq!(av.config.signing_space.nearbelly, 0.3);
        assert_eq!(av.config.signing_space.horiz_spacing, 0.8);
        assert_eq!(av.cas_morph_ids(), ["jawd"]);
        assert_eq!((av.texture.width, av.texture.height), (4, 4));
        std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
    }

    #[test]
    fn every_error_names_its_file() {
        let dir = folder("errors");
        let common = dir.join("../COMMON/config.xml");

        let moved = dir.join("../elsewhere.xml");
        std::fs::rename(&common, &moved).unwrap();
        let err = Avatar::load(&dir, None).unwrap_err().to_string();
        assert!(
            err.contains("COMMON") && err.contains("config.xml"),
            "{err}"
        );
        // An explicit COMMON is used instead of the default one.
        Avatar::load(&dir, Some(&moved)).unwrap();
        std::fs::rename(&moved, &common).unwrap();

        std::fs::write(
            dir.join("config.xml"),
            "<config><signingspace nearbelly=\"x\"/></config>",
        )
        .unwrap();
        let err = Avatar::load(&dir, None).unwrap_err();
        assert!(matches!(err, LoadError::Config { .. }), "{err}");
        assert!(err.to_string().contains("signingspace/@nearbelly"), "{err}");
        std::fs::write(dir.join("config.xml"), "<config>").unwrap();
        let err = Avatar::load(&dir, None).unwrap_err().to_string();
        assert!(err.contains("config.xml: line 1"), "{err}");
        std::fs::write(dir.join("config.xml"), "<config/>").unwrap();

        std::fs::write(
            dir.join("asd.xml"),
            "<avatarStaticData>\n<avatar/></avatarStaticData>",
        )
        .unwrap();
        let err = Avatar::load(&dir, None).unwrap_err().to_string();
        assert!(err.contains("asd.xml: line 2, column 1"), "{err}");

        let def = dir.join("avatardef.jarp");
        let bytes = std::fs::read(&def).unwrap();
        std::fs::write(&def, &bytes[..bytes.len() - 3]).unwrap();
        let err = Avatar::load(&dir, None).unwrap_err();
        assert!(matches!(err, LoadError::AvatarDef { .. }), "{err}");
        assert!(err.to_string().contains("avatardef.jarp"), "{err}");
        std::fs::remove_file(&def).unwrap();
        let err = Avatar::load(&dir, None).unwrap_err();
        assert!(matches!(err, LoadError::NoAvatarDef { .. }), "{err}");
        std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
    }

    #[test]
    fn text_files_may_have_a_bom_or_be_latin1() {
        assert_eq!(decode_text(b"\xef\xbb\xbf<a/>".to_vec()), "<a/>");
        assert_eq!(
            decode_text(b"<a n=\"Jos\xe9\"/>".to_vec()),
            "<a n=\"Jos\u{e9}\"/>"
        );
        assert_eq!(
            decode_text("<a n=\"\u{e9}\"/>".as_bytes().to_vec()),
            "<a n=\"\u{e9}\"/>"
        );
    }

    #[test]
    fn avatar_can_be_shared_across_threads() {
        fn shared<T: Send + Sync>() {}
        shared::<Avatar>();
    }
}
