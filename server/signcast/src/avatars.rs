//! Where the built-in avatars are.

use std::path::{Path, PathBuf};

use anyhow::Context;
use signcast_avatar::Avatar;
use signcast_synth::Rig;

/// The built-in avatars folder (a folder of avatar folders plus COMMON/): `$SIGNCAST_AVATARS`
/// if set, else ./avatars when run from the repository, else the one beside the sources this
/// binary was built from.
pub fn default_avatar_dir() -> anyhow::Result<PathBuf> {
    if let Some(dir) = std::env::var_os("SIGNCAST_AVATARS") {
        let dir = PathBuf::from(dir);
        anyhow::ensure!(
            dir.is_dir(),
            "SIGNCAST_AVATARS={} is not a folder",
            dir.display()
        );
        return Ok(dir);
    }
    let built_from = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars");
    for dir in [PathBuf::from("avatars"), built_from] {
        if dir.join("COMMON").join("config.xml").is_file() {
            return Ok(dir);
        }
    }
    anyhow::bail!(
        "no avatar folder: the repository's avatars/ folder was not found; pass the avatar \
         folder (a folder of avatar folders plus COMMON/) or set SIGNCAST_AVATARS"
    )
}

/// Load avatar `name` from `avatar_dir` (default: the built-in folder) over its COMMON config
/// (`common`, default DIR/COMMON/config.xml) and prepare it for synthesis (manual and nonmanual). Returns the avatar,
/// its rig and its folder.
pub fn load_for_synthesis(
    avatar_dir: Option<&Path>,
    name: &str,
    common: Option<&Path>,
) -> anyhow::Result<(Avatar, Rig, PathBuf)> {
    let avatar_dir = match avatar_dir {
        Some(d) => d.to_path_buf(),
        None => default_avatar_dir()?,
    };
    let dir = avatar_dir.join(name);
    let common = common
        .map(Path::to_path_buf)
        .unwrap_or_else(|| avatar_dir.join("COMMON").join("config.xml"));
    let avatar = Avatar::load(&dir, Some(&common))
        .with_context(|| format!("loading avatar {}", dir.display()))?;
    let rig = Rig::from_avatar(&avatar)
        .with_context(|| format!("preparing avatar {} for synthesis", dir.display()))?;
    Ok((avatar, rig, dir))
}
