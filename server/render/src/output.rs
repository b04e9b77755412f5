//! Where encoded bytes go: any writer, or a file or folder that appears only when complete
//! (temporary name, then rename), so a failed render leaves no partial output.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::RenderError;

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// A writer that is told when the output is complete. Files written through [`AtomicFile`]
/// are renamed into place then; plain writers are flushed.
pub trait Output: Write {
    fn commit(&mut self) -> io::Result<()> {
        self.flush()
    }
}

impl Output for Vec<u8> {}
impl Output for File {}
impl Output for io::Cursor<Vec<u8>> {}
impl Output for io::Sink {}
impl<W: Write> Output for BufWriter<W> {}
impl Output for Box<dyn Write + Send + '_> {}
impl<O: Output + ?Sized> Output for &mut O {
    fn commit(&mut self) -> io::Result<()> {
        (**self).commit()
    }
}

/// A name next to `path` for its temporary twin: same folder (so rename is atomic), hidden,
/// unique per process and call.
fn temp_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.partial-{}-{n}", std::process::id()))
}

pub(crate) fn io_error(path: &Path, source: io::Error) -> RenderError {
    RenderError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A file written under a temporary name and renamed to its real name on [`Output::commit`];
/// dropped uncommitted, the temporary file is removed.
#[derive(Debug)]
pub struct AtomicFile {
    file: Option<BufWriter<File>>,
    temp: PathBuf,
    path: PathBuf,
}

impl AtomicFile {
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        let path = path.as_ref().to_path_buf();
        let temp = temp_sibling(&path);
        let file = File::create(&temp).map_err(|e| io_error(&path, e))?;
        Ok(Self {
            file: Some(BufWriter::with_capacity(1 << 20, file)),
            temp,
            path,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write(buf),
            None => Err(io::Error::other("file already committed")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

impl Output for AtomicFile {
    fn commit(&mut self) -> io::Result<()> {
        let Some(file) = self.file.take() else {
            return Ok(());
        };
        let file = file.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        fs::rename(&self.temp, &self.path)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = fs::remove_file(&self.temp);
        }
    }
}

/// A folder filled under a temporary name and renamed into place on commit. An existing
/// folder at the target is replaced only if it holds nothing but `frame_*.png` files (an
/// earlier render); anything else is refused rather than deleted.
#[derive(Debug)]
pub struct AtomicDir {
    temp: PathBuf,
    path: PathBuf,
    committed: bool,
}

impl AtomicDir {
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        let path = path.as_ref().to_path_buf();
        // A trailing slash makes file_name() see the last component; normalise it away.
        let path: PathBuf = path.components().collect();
        check_replaceable(&path)?;
        let temp = temp_sibling(&path);
        fs::create_dir_all(&temp).map_err(|e| io_error(&path, e))?;
        Ok(Self {
            temp,
            path,
            committed: false,
        })
    }

    /// The temporary folder to write into.
    pub fn dir(&self) -> &Path {
        &self.temp
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn commit(&mut self) -> Result<(), RenderError> {
        if self.committed {
            return Ok(());
        }
        check_replaceable(&self.path)?;
        let old = if self.path.exists() {
            let old = temp_sibling(&self.path);
            fs::rename(&self.path, &old).map_err(|e| io_error(&self.path, e))?;
            Some(old)
        } else {
            None
        };
        fs::rename(&self.temp, &self.path).map_err(|e| io_error(&self.path, e))?;
        self.committed = true;
        if let Some(old) = old {
            let _ = fs::remove_dir_all(old);
        }
        Ok(())
    }
}

impl Drop for AtomicDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.temp);
        }
    }
}

fn check_replaceable(path: &Path) -> Result<(), RenderError> {
    let Ok(entries) = fs::read_dir(path) else {
        if path.exists() {
            return Err(RenderError::Settings(format!(
                "{} exists and is not a folder",
                path.display()
            )));
        }
        return Ok(());
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if !(name.starts_with("frame_") && name.ends_with(".png")) {
            return Err(RenderError::Settings(format!(
                "{} exists and holds {name}, which is not a rendered frame: choose an empty or new folder",
                path.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("signcast-render-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn file_appears_only_on_commit() {
        let d = scratch("atomic-file");
        let target = d.join("out.mp4");
        {
            let mut f = AtomicFile::create(&target).unwrap();
            f.write_all(b"partial").unwrap();
        }
        assert!(!target.exists());
        assert_eq!(
            fs::read_dir(&d).unwrap().count(),
            0,
            "temp file left behind"
        );
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"whole").unwrap();
        assert!(!target.exists());
        f.commit().unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"whole");
        let _ = fs::remove_dir_all(&d);
    }

    #[test]
    fn folder_replaces_only_earlier_frames() {
        let d = scratch("atomic-dir");
        let target = d.join("frames");
        {
            let dir = AtomicDir::create(&target).unwrap();
            fs::write(dir.dir().join("frame_00000.png"), b"x").unwrap();
        }
        assert!(!target.exists());
        let mut dir = AtomicDir::create(&target).unwrap();
        fs::write(dir.dir().join("frame_00000.png"), b"1").unwrap();
        dir.commit().unwrap();
        let mut again = AtomicDir::create(&target).unwrap();
        fs::write(again.dir().join("frame_00000.png"), b"2").unwrap();
        again.commit().unwrap();
        assert_eq!(fs::read(target.join("frame_00000.png")).unwrap(), b"2");
        fs::write(target.join("notes.txt"), b"mine").unwrap();
        assert!(matches!(
            AtomicDir::create(&target),
            Err(RenderError::Settings(_))
        ));
        let _ = fs::remove_dir_all(&d);
    }
}
