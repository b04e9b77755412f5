//! Where the built-in avatars are.

use std::path::{Path, PathBuf};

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
