//! Offscreen renderer: a skinned glTF avatar driven by a [`Clip`], drawn with wgpu on Vulkan
//! (Mesa's lavapipe where there is no GPU) into MP4 (H.264), PNG sequences (a folder or a tar
//! stream), animated PNG or GIF.
//!
//! The renderer knows nothing of SiGML: it takes a glb whose joint nodes are named by bone
//! (or carry the bone name as `extras.arp`) and a clip whose rotation for bone B replaces
//! node B's local rotation; morph weights go by morph target name.
//!
//! ```
//! use glam::{Quat, Vec3};
//! use signcast_clip::{BoneTrack, Clip, Curve};
//! use signcast_render::{Camera, CameraPreset, OutputFormat, RenderModel};
//!
//! // Formats follow the file name.
//! assert_eq!(OutputFormat::from_path("out.mp4".as_ref()), Some(OutputFormat::Mp4));
//! assert_eq!(OutputFormat::from_path("frames/".as_ref()), Some(OutputFormat::PngDir));
//! assert_eq!("face".parse::<CameraPreset>().unwrap(), CameraPreset::Face);
//!
//! // A broken glb is an error, not a panic.
//! assert!(RenderModel::from_glb(b"not a glb").is_err());
//!
//! // With a model and a GPU:
//! // let model = RenderModel::from_glb(&std::fs::read("avatar.glb")?)?;
//! // let mut renderer = Renderer::new(&RenderOptions::default())?;
//! // render_to_file(&mut renderer, &model, &clip, &RenderSettings::default(), "out.mp4".as_ref(), None)?;
//! let _clip = Clip {
//!     bones: vec![BoneTrack {
//!         bone: "RUPA".into(),
//!         rest_translation: Vec3::ZERO,
//!         rotation: Curve::constant(Quat::IDENTITY),
//!     }],
//!     morphs: vec![],
//!     signs: vec![],
//!     duration: 1.0,
//! };
//! let _camera = Camera::Preset(CameraPreset::UpperBody);
//! ```

mod camera;
mod model;
mod mp4;
mod output;
mod renderer;
mod sink;

use std::path::{Path, PathBuf};

pub use camera::{Camera, CameraPreset, CameraView};
pub use model::{ClipBinding, RenderModel, SkeletonNode};
pub use mp4::{Mp4Sink, default_bitrate};
pub use output::{AtomicDir, AtomicFile, Output};
pub use renderer::{
    Background, DEFAULT_MSAA, MSAA_PIXEL_BUDGET, RenderOptions, RenderSettings, RenderStats,
    Renderer,
};
pub use signcast_clip::Clip;
pub use sink::{
    ApngSink, FrameImage, FrameSink, GifSink, MemorySink, PngDirSink, TarPngSink, VideoInfo,
    encode_png, frame_file_name,
};

/// Everything that can go wrong in a render.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No usable Vulkan adapter. The CLI maps this to exit code 2.
    #[error("no Vulkan driver: install mesa-vulkan-drivers (Debian) ({0})")]
    NoGpu(String),
    /// The GPU reported an error while rendering.
    #[error("GPU: {0}")]
    Gpu(String),
    /// The glb cannot be used.
    #[error("avatar glb: {0}")]
    Model(String),
    /// Impossible render settings (size, frame rate, MSAA, output path).
    #[error("render settings: {0}")]
    Settings(String),
    /// An encoder refused the frames.
    #[error("{format} encoding: {message}")]
    Encode {
        format: &'static str,
        message: String,
    },
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl RenderError {
    /// True when the machine has no Vulkan driver (exit code 2 in the CLI).
    pub fn is_no_gpu(&self) -> bool {
        matches!(self, RenderError::NoGpu(_))
    }
}

/// Output formats for [`render_to_file`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// H.264 in MP4 (`.mp4`).
    Mp4,
    /// A folder of `frame_00000.png` … (a path ending in `/`, an existing folder, or no
    /// extension).
    PngDir,
    /// A tar of `frame_00000.png` … (`.tar`).
    Tar,
    /// Animated PNG (`.png`, `.apng`).
    Apng,
    /// Animated GIF (`.gif`).
    Gif,
}

impl OutputFormat {
    /// The format a path asks for, or `None` for an unknown extension.
    pub fn from_path(path: &Path) -> Option<OutputFormat> {
        let s = path.to_string_lossy();
        if s.ends_with('/') || s.ends_with(std::path::MAIN_SEPARATOR) || path.is_dir() {
            return Some(OutputFormat::PngDir);
        }
        match path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .as_deref()
        {
            None => Some(OutputFormat::PngDir),
            Some("mp4") => Some(OutputFormat::Mp4),
            Some("tar") => Some(OutputFormat::Tar),
            Some("png" | "apng") => Some(OutputFormat::Apng),
            Some("gif") => Some(OutputFormat::Gif),
            Some(_) => None,
        }
    }

    /// A sink writing this format to `path` atomically.
    pub fn file_sink(self, path: &Path) -> Result<Box<dyn FrameSink>, RenderError> {
        Ok(match self {
            OutputFormat::Mp4 => Box::new(Mp4Sink::create(path)?),
            OutputFormat::PngDir => Box::new(PngDirSink::new(path)),
            OutputFormat::Tar => Box::new(TarPngSink::create(path)?),
            OutputFormat::Apng => Box::new(ApngSink::create(path)?),
            OutputFormat::Gif => Box::new(GifSink::create(path)?),
        })
    }
}

/// Render `clip` to `path` in `format` (or the format its name asks for). The output appears
/// only when complete.
pub fn render_to_file(
    renderer: &mut Renderer,
    model: &RenderModel,
    clip: &Clip,
    settings: &RenderSettings,
    path: &Path,
    format: Option<OutputFormat>,
) -> Result<RenderStats, RenderError> {
    let format = match format.or_else(|| OutputFormat::from_path(path)) {
        Some(f) => f,
        None => {
            return Err(RenderError::Settings(format!(
                "{}: unknown output type (use .mp4, .png, .apng, .gif, .tar or a folder/)",
                path.display()
            )));
        }
    };
    let mut sink = format.file_sink(path)?;
    renderer.render_clip(model, clip, settings, sink.as_mut())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The service moves renderers and models into worker threads.
    #[test]
    fn renderer_models_and_sinks_cross_threads() {
        fn send<T: Send>() {}
        fn sync<T: Sync>() {}
        send::<Renderer>();
        send::<RenderModel>();
        sync::<RenderModel>();
        send::<Mp4Sink<Vec<u8>>>();
        send::<TarPngSink<Vec<u8>>>();
        send::<ApngSink<Vec<u8>>>();
        send::<GifSink<Vec<u8>>>();
        send::<PngDirSink>();
    }

    #[test]
    fn formats_follow_the_file_name() {
        let f = |p: &str| OutputFormat::from_path(Path::new(p));
        assert_eq!(f("a/b.MP4"), Some(OutputFormat::Mp4));
        assert_eq!(f("x.gif"), Some(OutputFormat::Gif));
        assert_eq!(f("x.apng"), Some(OutputFormat::Apng));
        assert_eq!(f("x.png"), Some(OutputFormat::Apng));
        assert_eq!(f("x.tar"), Some(OutputFormat::Tar));
        assert_eq!(f("out/frames"), Some(OutputFormat::PngDir));
        assert_eq!(f("x.webm"), None);
    }
}
