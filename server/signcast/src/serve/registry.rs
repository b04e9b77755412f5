//! The avatar registry: every avatar of the configured folders, loaded at start, shared as
//! `Arc` and replaced whole (atomically, under a short write lock) on reload. A failed reload
//! keeps the previous registry.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock, RwLock};

use signcast_avatar::avatar::Avatar;
use signcast_proto::v1;

/// One bone of an avatar's rig as clients see it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RigBone {
    pub name: String,
    pub parent: Option<usize>,
    /// Metres, x y z.
    pub rest_translation: [f32; 3],
    /// x y z w.
    pub rest_rotation: [f32; 4],
}

/// A loaded avatar and what the service derives from it once.
#[derive(Debug)]
pub struct AvatarEntry {
    pub name: String,
    pub avatar: Avatar,
    /// asd.xml joints, parents before children.
    pub bones: Vec<RigBone>,
    /// CAS morph ids, in order.
    pub morphs: Vec<String>,
    /// What synthesis needs, prepared once at load (or why this avatar cannot sign).
    rig: Result<signcast_synth::Rig, String>,
    /// The glb, built on first request (export is much slower than a lookup).
    glb: OnceLock<Result<Arc<[u8]>, String>>,
}

impl AvatarEntry {
    pub fn new(name: String, avatar: Avatar) -> Self {
        let scale = avatar.asd.scale;
        let bones = avatar
            .asd
            .joints
            .iter()
            .map(|j| {
                let t = j.position * scale;
                RigBone {
                    name: j.name.clone(),
                    parent: j.parent,
                    rest_translation: t.to_array(),
                    rest_rotation: j.rotation.to_array(),
                }
            })
            .collect();
        let morphs = avatar.cas_morph_ids();
        let rig = signcast_synth::Rig::from_avatar(&avatar).map_err(|e| e.to_string());
        Self {
            name,
            avatar,
            bones,
            morphs,
            rig,
            glb: OnceLock::new(),
        }
    }

    /// The synthesis rig, or why the avatar cannot sign.
    pub fn rig(&self) -> Result<&signcast_synth::Rig, String> {
        self.rig
            .as_ref()
            .map_err(|e| format!("avatar {:?} cannot sign: {e}", self.name))
    }

    /// The avatar as binary glTF, or why there is none.
    pub fn glb(&self) -> Result<Arc<[u8]>, String> {
        self.glb.get_or_init(|| export_glb(&self.avatar)).clone()
    }

    pub fn summary(&self) -> v1::AvatarSummary {
        v1::AvatarSummary {
            name: self.name.clone(),
            bone_count: u32::try_from(self.bones.len()).unwrap_or(u32::MAX),
            morph_count: u32::try_from(self.morphs.len()).unwrap_or(u32::MAX),
            has_glb: true,
        }
    }

    pub fn to_proto(&self, with_glb: bool) -> Result<v1::AvatarAsset, String> {
        let glb = if with_glb {
            self.glb()?.to_vec()
        } else {
            Vec::new()
        };
        Ok(v1::AvatarAsset {
            name: self.name.clone(),
            bones: self
                .bones
                .iter()
                .map(|b| v1::Bone {
                    name: b.name.clone(),
                    parent: b.parent.and_then(|p| i32::try_from(p).ok()).unwrap_or(-1),
                    rest_translation: b.rest_translation.to_vec(),
                    rest_rotation: b.rest_rotation.to_vec(),
                })
                .collect(),
            morphs: self.morphs.clone(),
            glb,
        })
    }
}

fn export_glb(avatar: &Avatar) -> Result<Arc<[u8]>, String> {
    avatar
        .to_glb()
        .map(Arc::from)
        .map_err(|e| format!("avatar {:?}: glb export failed: {e}", avatar.name))
}

/// All avatars, by name.
#[derive(Debug, Default)]
pub struct Registry {
    pub avatars: BTreeMap<String, Arc<AvatarEntry>>,
    /// Folders that were skipped, with the reason (shown in logs and on reload).
    pub skipped: Vec<String>,
}

impl Registry {
    /// Load every avatar folder in `dirs` (each a folder of avatar folders plus COMMON/).
    /// A folder that fails to load is skipped with its reason; no avatar at all is an error.
    pub fn load(dirs: &[PathBuf]) -> anyhow::Result<Registry> {
        let mut reg = Registry::default();
        for dir in dirs {
            let entries = std::fs::read_dir(dir)
                .map_err(|e| anyhow::anyhow!("avatar folder {}: {e}", dir.display()))?;
            let mut subdirs: Vec<PathBuf> = entries
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.is_dir())
                .collect();
            subdirs.sort();
            let common = dir.join("COMMON").join("config.xml");
            for sub in subdirs {
                let Some(name) = sub.file_name().map(|n| n.to_string_lossy().into_owned()) else {
                    continue;
                };
                if name == "COMMON" || name.starts_with('.') {
                    continue;
                }
                if let Err(why) = validate_name(&name) {
                    reg.skipped.push(format!("{}: {why}", sub.display()));
                    continue;
                }
                if !looks_like_avatar(&sub) {
                    continue;
                }
                if reg.avatars.contains_key(&name) {
                    reg.skipped.push(format!(
                        "{}: a previous folder already has {name:?}",
                        sub.display()
                    ));
                    continue;
                }
                let common = common.is_file().then_some(common.as_path());
                match Avatar::load(&sub, common) {
                    Ok(avatar) => {
                        let entry = AvatarEntry::new(name.clone(), avatar);
                        reg.avatars.insert(name, Arc::new(entry));
                    }
                    Err(e) => reg.skipped.push(format!("{}: {e}", sub.display())),
                }
            }
        }
        for s in &reg.skipped {
            tracing::warn!("avatar skipped: {s}");
        }
        if reg.avatars.is_empty() {
            let list: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
            anyhow::bail!(
                "no avatar could be loaded from {} (each must hold avatar folders plus COMMON/){}",
                list.join(", "),
                if reg.skipped.is_empty() {
                    String::new()
                } else {
                    format!(": {}", reg.skipped.join("; "))
                }
            );
        }
        Ok(reg)
    }

    pub fn get(&self, name: &str) -> Option<&Arc<AvatarEntry>> {
        self.avatars.get(name)
    }
}

fn looks_like_avatar(dir: &Path) -> bool {
    dir.join("asd.xml").is_file()
}

/// Avatar names are folder names and appear in URLs: ASCII letters, digits, `_` and `-`,
/// starting with a letter or digit, at most 64 characters. This rules out `..`, `/`, `\`,
/// `%` and anything else a path or URL could be tricked with.
pub fn validate_name(name: &str) -> Result<(), &'static str> {
    let ok_first = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphanumeric());
    if name.is_empty() || name.len() > 64 {
        return Err("avatar names must have 1 to 64 characters");
    }
    if !ok_first
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return Err(
            "avatar names may only hold ASCII letters, digits, '_' and '-', starting with a letter or digit",
        );
    }
    Ok(())
}

/// The live registry: readers take an `Arc` snapshot, reload swaps it.
#[derive(Debug)]
pub struct Shared {
    current: RwLock<Arc<Registry>>,
    dirs: Vec<PathBuf>,
}

impl Shared {
    pub fn new(registry: Registry, dirs: Vec<PathBuf>) -> Self {
        Self {
            current: RwLock::new(Arc::new(registry)),
            dirs,
        }
    }

    pub fn snapshot(&self) -> Arc<Registry> {
        match self.current.read() {
            Ok(g) => g.clone(),
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }

    /// Load the folders again and swap the result in; on failure the old registry stays.
    pub fn reload(&self) -> anyhow::Result<Arc<Registry>> {
        let fresh = Arc::new(Registry::load(&self.dirs)?);
        match self.current.write() {
            Ok(mut g) => *g = fresh.clone(),
            Err(poisoned) => *poisoned.into_inner() = fresh.clone(),
        }
        Ok(fresh)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_could_escape_a_folder_are_rejected() {
        for good in ["anna", "Anna_2", "robot-boy", "x"] {
            assert!(validate_name(good).is_ok(), "{good}");
        }
        for bad in [
            "",
            "..",
            "../etc",
            "a/b",
            "a\\b",
            ".hidden",
            "-x",
            "a b",
            "anna%2f",
            "é",
            &"a".repeat(65),
        ] {
            assert!(validate_name(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn an_empty_folder_is_a_clear_error() {
        let dir = std::env::temp_dir().join(format!("signcast-empty-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("COMMON")).unwrap();
        let err = Registry::load(std::slice::from_ref(&dir))
            .unwrap_err()
            .to_string();
        assert!(err.contains("no avatar could be loaded"), "{err}");
        assert!(Registry::load(&[dir.join("missing")]).is_err());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
