//! Frame sinks: where rendered frames go (MP4, PNG folder, PNG tar stream, APNG, GIF, memory).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::RenderError;
use crate::output::{AtomicDir, AtomicFile, Output, io_error};

/// What a sink is told before the first frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VideoInfo {
    pub width: u32,
    pub height: u32,
    pub fps: f32,
    /// Number of frames that will follow.
    pub frame_count: usize,
    /// The background is transparent (alpha 0 where nothing is drawn).
    pub transparent: bool,
}

/// One rendered frame: tightly packed RGBA8, sRGB, rows top to bottom.
#[derive(Debug, Clone, Copy)]
pub struct FrameImage<'a> {
    pub index: usize,
    pub width: u32,
    pub height: u32,
    pub rgba: &'a [u8],
}

/// Receives the frames of a render in order. `finish` completes the output (files appear
/// only then); a sink dropped without `finish` leaves nothing behind.
pub trait FrameSink {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError>;
    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError>;
    fn finish(&mut self) -> Result<(), RenderError>;
}

fn encode_error(format: &'static str, message: impl std::fmt::Display) -> RenderError {
    RenderError::Encode {
        format,
        message: message.to_string(),
    }
}

fn commit_error(format: &'static str, e: std::io::Error) -> RenderError {
    encode_error(format, format!("writing the output: {e}"))
}

fn not_begun(format: &'static str) -> RenderError {
    encode_error(format, "frame before begin()")
}

fn check_frame(
    info: Option<&VideoInfo>,
    frame: &FrameImage<'_>,
    format: &'static str,
) -> Result<(), RenderError> {
    let info = info.ok_or_else(|| not_begun(format))?;
    let expected = info.width as usize * info.height as usize * 4;
    if frame.width != info.width || frame.height != info.height || frame.rgba.len() != expected {
        return Err(encode_error(
            format,
            format!(
                "frame {} is {}×{} ({} bytes), the stream is {}×{}",
                frame.index,
                frame.width,
                frame.height,
                frame.rgba.len(),
                info.width,
                info.height
            ),
        ));
    }
    Ok(())
}

/// Keeps every frame in memory (tests, previews, one-frame renders).
#[derive(Debug, Default)]
pub struct MemorySink {
    pub info: Option<VideoInfo>,
    /// RGBA8 frames in order.
    pub frames: Vec<Vec<u8>>,
    pub finished: bool,
}

impl FrameSink for MemorySink {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        self.info = Some(*info);
        self.frames.clear();
        Ok(())
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        check_frame(self.info.as_ref(), frame, "memory")?;
        self.frames.push(frame.rgba.to_vec());
        Ok(())
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        self.finished = true;
        Ok(())
    }
}

/// Encode one RGBA8 frame as PNG (fast compression: frames are many and short-lived).
pub fn encode_png(
    w: impl Write,
    width: u32,
    height: u32,
    rgba: &[u8],
    transparent: bool,
) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(w, width, height);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    if transparent {
        enc.set_color(png::ColorType::Rgba);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgba)?;
        writer.finish()
    } else {
        enc.set_color(png::ColorType::Rgb);
        let rgb: Vec<u8> = rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        let mut writer = enc.write_header()?;
        writer.write_image_data(&rgb)?;
        writer.finish()
    }
}

/// The file name of frame `index` in a PNG sequence.
pub fn frame_file_name(index: usize) -> String {
    format!("frame_{index:05}.png")
}

/// A folder of `frame_00000.png` … written into a temporary folder and renamed into place
/// on finish.
#[derive(Debug)]
pub struct PngDirSink {
    path: PathBuf,
    dir: Option<AtomicDir>,
    info: Option<VideoInfo>,
}

impl PngDirSink {
    pub fn new(path: impl AsRef<Path>) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            dir: None,
            info: None,
        }
    }
}

impl FrameSink for PngDirSink {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        self.dir = Some(AtomicDir::create(&self.path)?);
        self.info = Some(*info);
        Ok(())
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        check_frame(self.info.as_ref(), frame, "png")?;
        let (Some(dir), Some(info)) = (&self.dir, &self.info) else {
            return Err(not_begun("png"));
        };
        let path = dir.dir().join(frame_file_name(frame.index));
        let file = File::create(&path).map_err(|e| io_error(&path, e))?;
        let mut w = BufWriter::new(file);
        encode_png(
            &mut w,
            frame.width,
            frame.height,
            frame.rgba,
            info.transparent,
        )
        .map_err(|e| encode_error("png", e))?;
        w.flush().map_err(|e| io_error(&path, e))
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        self.dir.as_mut().ok_or_else(|| not_begun("png"))?.commit()
    }
}

/// A tar stream (ustar, via the `tar` crate) of `frame_00000.png` …: for services that
/// answer with one body.
pub struct TarPngSink<W: Output> {
    builder: Option<tar::Builder<W>>,
    info: Option<VideoInfo>,
    png: Vec<u8>,
}

impl TarPngSink<AtomicFile> {
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        Ok(Self::new(AtomicFile::create(path)?))
    }
}

impl<W: Output> std::fmt::Debug for TarPngSink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TarPngSink")
            .field("info", &self.info)
            .finish_non_exhaustive()
    }
}

impl<W: Output> TarPngSink<W> {
    pub fn new(writer: W) -> Self {
        Self {
            builder: Some(tar::Builder::new(writer)),
            info: None,
            png: Vec::new(),
        }
    }
}

impl<W: Output> FrameSink for TarPngSink<W> {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        self.info = Some(*info);
        Ok(())
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        check_frame(self.info.as_ref(), frame, "tar")?;
        let (Some(b), Some(info)) = (&mut self.builder, &self.info) else {
            return Err(not_begun("tar"));
        };
        self.png.clear();
        encode_png(
            &mut self.png,
            frame.width,
            frame.height,
            frame.rgba,
            info.transparent,
        )
        .map_err(|e| encode_error("png", e))?;
        let mut header = tar::Header::new_ustar();
        header.set_size(self.png.len() as u64);
        header.set_mode(0o644);
        // A fixed time keeps the archive reproducible.
        header.set_mtime(0);
        header.set_entry_type(tar::EntryType::Regular);
        b.append_data(&mut header, frame_file_name(frame.index), &self.png[..])
            .map_err(|e| encode_error("tar", e))
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        let b = self.builder.take().ok_or_else(|| not_begun("tar"))?;
        let mut w = b.into_inner().map_err(|e| commit_error("tar", e))?;
        w.commit().map_err(|e| commit_error("tar", e))
    }
}

/// Frame delay in hundredths of a second for frame `index` so that the running total stays
/// on the clip's clock (GIF delays are whole centiseconds).
fn gif_delay(index: usize, fps: f32) -> u16 {
    let at = |i: usize| (i as f64 * 100.0 / f64::from(fps)).round() as i64;
    (at(index + 1) - at(index)).clamp(1, i64::from(u16::MAX)) as u16
}

/// A writer handed to an encoder that keeps it until its own `finish` (the png crate), so
/// that the sink can take it back afterwards and commit it.
#[derive(Debug)]
struct Lent<W>(Arc<Mutex<W>>);

impl<W: Write> Write for Lent<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0
            .lock()
            .map_err(|_| std::io::Error::other("writer lock poisoned"))?
            .write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.0
            .lock()
            .map_err(|_| std::io::Error::other("writer lock poisoned"))?
            .flush()
    }
}

/// Animated PNG, for short previews (lossless, alpha kept).
pub struct ApngSink<W: Output> {
    writer: Arc<Mutex<W>>,
    info: Option<VideoInfo>,
    png: Option<png::Writer<Lent<W>>>,
}

impl ApngSink<AtomicFile> {
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        Ok(Self::new(AtomicFile::create(path)?))
    }
}

impl<W: Output> std::fmt::Debug for ApngSink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ApngSink")
            .field("info", &self.info)
            .finish_non_exhaustive()
    }
}

impl<W: Output> ApngSink<W> {
    pub fn new(writer: W) -> Self {
        Self {
            writer: Arc::new(Mutex::new(writer)),
            info: None,
            png: None,
        }
    }
}

impl<W: Output> FrameSink for ApngSink<W> {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        let frames = u32::try_from(info.frame_count.max(1))
            .map_err(|_| encode_error("apng", "too many frames"))?;
        let mut enc = png::Encoder::new(Lent(Arc::clone(&self.writer)), info.width, info.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        let e = |e| encode_error("apng", e);
        enc.set_animated(frames, 0).map_err(e)?;
        // Delay as a fraction: 1/25 s exactly, or hundredths for fractional rates.
        let (num, den) = if info.fps.fract() == 0.0 && info.fps >= 1.0 && info.fps <= 65535.0 {
            (1, info.fps as u16)
        } else {
            (100, (info.fps * 100.0).round().clamp(1.0, 65535.0) as u16)
        };
        enc.set_frame_delay(num, den).map_err(e)?;
        self.png = Some(enc.write_header().map_err(e)?);
        self.info = Some(*info);
        Ok(())
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        check_frame(self.info.as_ref(), frame, "apng")?;
        let w = self.png.as_mut().ok_or_else(|| not_begun("apng"))?;
        w.write_image_data(frame.rgba)
            .map_err(|e| encode_error("apng", e))
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        let png = self.png.take().ok_or_else(|| not_begun("apng"))?;
        png.finish().map_err(|e| encode_error("apng", e))?;
        let mut w = self
            .writer
            .lock()
            .map_err(|_| encode_error("apng", "writer lock poisoned"))?;
        w.commit().map_err(|e| commit_error("apng", e))
    }
}

/// GIF, for short previews (256 colours per frame; slow quantisation).
pub struct GifSink<W: Output> {
    writer: Option<W>,
    encoder: Option<gif::Encoder<W>>,
    info: Option<VideoInfo>,
    scratch: Vec<u8>,
}

impl GifSink<AtomicFile> {
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        Ok(Self::new(AtomicFile::create(path)?))
    }
}

impl<W: Output> std::fmt::Debug for GifSink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GifSink")
            .field("info", &self.info)
            .finish_non_exhaustive()
    }
}

impl<W: Output> GifSink<W> {
    pub fn new(writer: W) -> Self {
        Self {
            writer: Some(writer),
            encoder: None,
            info: None,
            scratch: Vec::new(),
        }
    }
}

impl<W: Output> FrameSink for GifSink<W> {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        let (Ok(w), Ok(h)) = (u16::try_from(info.width), u16::try_from(info.height)) else {
            return Err(encode_error("gif", "GIF frames are at most 65535×65535"));
        };
        let writer = self.writer.take().ok_or_else(|| not_begun("gif"))?;
        let mut enc = gif::Encoder::new(writer, w, h, &[]).map_err(|e| encode_error("gif", e))?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(|e| encode_error("gif", e))?;
        self.encoder = Some(enc);
        self.info = Some(*info);
        Ok(())
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        check_frame(self.info.as_ref(), frame, "gif")?;
        let (Some(enc), Some(info)) = (&mut self.encoder, &self.info) else {
            return Err(not_begun("gif"));
        };
        self.scratch.clear();
        self.scratch.extend_from_slice(frame.rgba);
        // Sizes were checked in begin(); speed 10 is the crate's suggested balance.
        let mut f = gif::Frame::from_rgba_speed(
            frame.width as u16,
            frame.height as u16,
            &mut self.scratch,
            10,
        );
        f.delay = gif_delay(frame.index, info.fps);
        f.dispose = gif::DisposalMethod::Background;
        enc.write_frame(&f).map_err(|e| encode_error("gif", e))
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        let enc = self.encoder.take().ok_or_else(|| not_begun("gif"))?;
        let mut w = enc.into_inner().map_err(|e| encode_error("gif", e))?;
        w.commit().map_err(|e| commit_error("gif", e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gif_delays_keep_the_clip_clock() {
        for fps in [25.0f32, 30.0, 24.0, 12.5] {
            let n = 300;
            let total: u32 = (0..n).map(|i| u32::from(gif_delay(i, fps))).sum();
            let expected = (n as f32 * 100.0 / fps).round() as u32;
            assert!(
                total.abs_diff(expected) <= 1,
                "fps {fps}: {total} vs {expected}"
            );
        }
    }
}
