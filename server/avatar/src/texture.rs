//! The texture an avatardef references: a PNG next to it in the avatar folder (or, in files
//! no sample has, embedded), read as bytes with its size taken from the PNG header.

use crate::avatardef::{EmbeddedImage, TextureRef};
use std::path::{Path, PathBuf};

/// A PNG texture: the file's bytes, unchanged (glTF export embeds them as they are).
#[derive(Clone, PartialEq, Eq)]
pub struct Texture {
    /// File name as referenced by the avatardef.
    pub file_name: String,
    /// The PNG file.
    pub png: Vec<u8>,
    /// Width in pixels, from the PNG header.
    pub width: u32,
    /// Height in pixels, from the PNG header.
    pub height: u32,
}

impl std::fmt::Debug for Texture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Texture")
            .field("file_name", &self.file_name)
            .field("png_bytes", &self.png.len())
            .field("width", &self.width)
            .field("height", &self.height)
            .finish()
    }
}

/// Why the texture could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// The referenced file is not in the avatar folder.
    #[error("texture {file_name:?} not found in {dir}")]
    Missing {
        /// Referenced name.
        file_name: String,
        /// Avatar folder searched.
        dir: PathBuf,
    },
    /// The file exists but could not be read.
    #[error("reading texture {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The bytes are not a readable PNG.
    #[error("texture {file_name:?} is not a valid PNG: {message}")]
    NotPng {
        /// Referenced name.
        file_name: String,
        /// The decoder's message.
        message: String,
    },
    /// The avatardef asks for a format other than PNG (TGA, JIB).
    #[error("texture {file_name:?}: only PNG textures are supported (flags say TGA or JIB)")]
    Unsupported {
        /// Referenced name.
        file_name: String,
    },
    /// The file name tries to leave the avatar folder.
    #[error("texture name {0:?} is not a plain file name in the avatar folder")]
    BadName(String),
}

/// Width and height from a PNG's header.
///
/// # Errors
/// [`TextureError::NotPng`] when the header cannot be decoded.
pub fn png_size(file_name: &str, png: &[u8]) -> Result<(u32, u32), TextureError> {
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let reader = decoder.read_info().map_err(|e| TextureError::NotPng {
        file_name: file_name.to_string(),
        message: e.to_string(),
    })?;
    let info = reader.info();
    Ok((info.width, info.height))
}

/// Load the texture `reference` names from avatar folder `dir` (or from the embedded bytes).
/// An exact file name is tried first, then a case-insensitive match in the folder.
///
/// # Errors
/// [`TextureError`] when the file is missing, unreadable, not a PNG, or the name has a path in it.
pub fn load(dir: &Path, reference: &TextureRef) -> Result<Texture, TextureError> {
    let file_name = reference.file_name.clone();
    let png = match &reference.embedded {
        Some(EmbeddedImage::Png(bytes)) => bytes.clone(),
        Some(EmbeddedImage::JibRaw(_)) => return Err(TextureError::Unsupported { file_name }),
        None => {
            if !reference.is_png()
                || reference.flags[TextureRef::FLAG_TGA] && !reference.flags[TextureRef::FLAG_PNG]
            {
                return Err(TextureError::Unsupported { file_name });
            }
            let path = find(dir, &file_name)?;
            std::fs::read(&path).map_err(|source| TextureError::Io { path, source })?
        }
    };
    let (width, height) = png_size(&file_name, &png)?;
    Ok(Texture {
        file_name,
        png,
        width,
        height,
    })
}

fn find(dir: &Path, file_name: &str) -> Result<PathBuf, TextureError> {
    let plain = Path::new(file_name);
    if file_name.is_empty() || plain.components().count() != 1 || plain.file_name().is_none() {
        return Err(TextureError::BadName(file_name.to_string()));
    }
    let exact = dir.join(file_name);
    if exact.is_file() {
        return Ok(exact);
    }
    let wanted = file_name.to_lowercase();
    let entries = std::fs::read_dir(dir).map_err(|source| TextureError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    for entry in entries.flatten() {
        if entry.file_name().to_string_lossy().to_lowercase() == wanted && entry.path().is_file() {
            return Ok(entry.path());
        }
    }
    Err(TextureError::Missing {
        file_name: file_name.to_string(),
        dir: dir.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A real PNG of the given size, encoded with the `png` crate.
    fn png_of(width: u32, height: u32) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, width, height);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().unwrap();
            w.write_image_data(&vec![128u8; (width * height * 4) as usize])
                .unwrap();
        }
        out
    }

    fn reference(name: &str) -> TextureRef {
        let mut flags = [false; 12];
        flags[TextureRef::FLAG_PNG] = true;
        TextureRef {
            file_name: name.into(),
            flags,
            embedded: None,
        }
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("signcast-texture-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn reads_size_from_png_header_and_matches_case_insensitively() {
        let dir = temp_dir("ok");
        std::fs::write(dir.join("Skin.PNG"), png_of(16, 8)).unwrap();
        let t = load(&dir, &reference("skin.png")).unwrap();
        assert_eq!((t.width, t.height), (16, 8));
        assert_eq!(&t.png[1..4], b"PNG");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_and_bad_textures_are_clear_errors() {
        let dir = temp_dir("bad");
        let e = load(&dir, &reference("anna.png")).unwrap_err();
        assert!(matches!(e, TextureError::Missing { .. }), "{e}");
        assert!(e.to_string().contains("anna.png"));
        std::fs::write(dir.join("junk.png"), b"not a png").unwrap();
        assert!(matches!(
            load(&dir, &reference("junk.png")),
            Err(TextureError::NotPng { .. })
        ));
        assert!(matches!(
            load(&dir, &reference("../x.png")),
            Err(TextureError::BadName(_))
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn embedded_png_needs_no_file() {
        let mut r = reference("whatever.png");
        r.flags[TextureRef::FLAG_EMBEDDED] = true;
        r.embedded = Some(EmbeddedImage::Png(png_of(4, 2)));
        let t = load(Path::new("/nonexistent"), &r).unwrap();
        assert_eq!((t.width, t.height), (4, 2));
    }
}
