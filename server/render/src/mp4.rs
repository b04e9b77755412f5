//! MP4 output: H.264 from openh264 (bundled source, BSD), Annex B straight into muxide's
//! fast-start MP4 writer. One sample per frame at the clip rate, so the duration is
//! frames / fps.

use std::path::Path;

use muxide::api::{Muxer, MuxerBuilder, VideoCodec};
use openh264::OpenH264API;
use openh264::encoder::{
    BitRate, Complexity, Encoder, EncoderConfig, FrameRate, FrameType, IntraFramePeriod, QpRange,
    RateControlMode, UsageType,
};
use openh264::formats::{RgbaSliceU8, YUVBuffer};

use crate::RenderError;
use crate::output::{AtomicFile, Output};
use crate::sink::{FrameImage, FrameSink, VideoInfo};

fn err(message: impl std::fmt::Display) -> RenderError {
    RenderError::Encode {
        format: "mp4",
        message: message.to_string(),
    }
}

struct Stream<W: Output> {
    encoder: Encoder,
    muxer: Muxer<W>,
    yuv: YUVBuffer,
    annex_b: Vec<u8>,
    fps: f64,
}

/// H.264 in MP4 (fast start: the index comes first, so it plays while downloading).
/// Width and height must be even (4:2:0 chroma).
pub struct Mp4Sink<W: Output> {
    writer: Option<W>,
    stream: Option<Stream<W>>,
    info: Option<VideoInfo>,
    bitrate: Option<u32>,
    qp: (u8, u8),
}

impl<W: Output> std::fmt::Debug for Mp4Sink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mp4Sink")
            .field("info", &self.info)
            .field("bitrate", &self.bitrate)
            .finish_non_exhaustive()
    }
}

impl Mp4Sink<AtomicFile> {
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        Ok(Self::new(AtomicFile::create(path)?))
    }
}

impl<W: Output> Mp4Sink<W> {
    pub fn new(writer: W) -> Self {
        Self {
            writer: Some(writer),
            stream: None,
            info: None,
            bitrate: None,
            qp: (16, 26),
        }
    }

    /// Nominal bit rate in bits/s, passed to the encoder for its level choice. Quality is
    /// set by the QP range instead (see [`Self::with_qp`]): openh264 can only hold a bit
    /// rate by skipping frames, and the file must keep every frame.
    pub fn with_bitrate(mut self, bits_per_second: u32) -> Self {
        self.bitrate = Some(bits_per_second);
        self
    }

    /// Quantiser range (0..=51, lower is better; default 16..=26, about 40 dB PSNR on the
    /// default avatar).
    pub fn with_qp(mut self, min: u8, max: u8) -> Self {
        self.qp = (min.min(51), max.clamp(min.min(51), 51));
        self
    }
}

/// The default bit rate: 0.1 bit per pixel per frame (≈ 2.3 Mbit/s at 720p25), far above
/// openh264's 120 kbit/s default that smears hands.
pub fn default_bitrate(width: u32, height: u32, fps: f32) -> u32 {
    let bps = f64::from(width) * f64::from(height) * f64::from(fps) * 0.1;
    bps.clamp(400_000.0, 50_000_000.0) as u32
}

impl<W: Output> FrameSink for Mp4Sink<W> {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        if !info.width.is_multiple_of(2)
            || !info.height.is_multiple_of(2)
            || info.width < 16
            || info.height < 16
        {
            return Err(err(format!(
                "H.264 needs an even size of at least 16×16, got {}×{}",
                info.width, info.height
            )));
        }
        if !(info.fps.is_finite() && info.fps > 0.0) {
            return Err(err(format!("frame rate {} is not positive", info.fps)));
        }
        let bitrate = self
            .bitrate
            .unwrap_or_else(|| default_bitrate(info.width, info.height, info.fps));
        // Keyframe every two seconds for seeking; never skip frames: the file must hold one
        // sample per clip frame. Without skipping openh264 cannot hold a bit rate, so rate
        // control is off and the QP range sets the quality.
        let keyframe_every = (info.fps * 2.0).round().max(1.0) as u32;
        let config = EncoderConfig::new()
            .usage_type(UsageType::CameraVideoRealTime)
            .bitrate(BitRate::from_bps(bitrate))
            .max_frame_rate(FrameRate::from_hz(info.fps))
            .skip_frames(false)
            .rate_control_mode(RateControlMode::Off)
            .qp(QpRange::new(self.qp.0, self.qp.1))
            .intra_frame_period(IntraFramePeriod::from_num_frames(keyframe_every))
            // Synthetic frames on a plain background: the analysis passes buy little and
            // cost a third of the encoding time.
            .complexity(Complexity::Low)
            .scene_change_detect(false)
            .background_detection(false)
            .adaptive_quantization(false);
        let encoder = Encoder::with_api_config(OpenH264API::from_source(), config).map_err(err)?;
        let writer = self
            .writer
            .take()
            .ok_or_else(|| err("begin() called twice"))?;
        let muxer = MuxerBuilder::new(writer)
            .video(
                VideoCodec::H264,
                info.width,
                info.height,
                f64::from(info.fps),
            )
            .with_fast_start(true)
            .build()
            .map_err(err)?;
        self.stream = Some(Stream {
            encoder,
            muxer,
            yuv: YUVBuffer::new(info.width as usize, info.height as usize),
            annex_b: Vec::new(),
            fps: f64::from(info.fps),
        });
        self.info = Some(*info);
        Ok(())
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        let (Some(s), Some(info)) = (&mut self.stream, &self.info) else {
            return Err(err("frame before begin()"));
        };
        if frame.width != info.width
            || frame.height != info.height
            || frame.rgba.len() != info.width as usize * info.height as usize * 4
        {
            return Err(err(format!(
                "frame {} is {}×{}, the stream is {}×{}",
                frame.index, frame.width, frame.height, info.width, info.height
            )));
        }
        s.yuv.read_rgba8(RgbaSliceU8::new(
            frame.rgba,
            (frame.width as usize, frame.height as usize),
        ));
        let bitstream = s.encoder.encode(&s.yuv).map_err(err)?;
        let key = matches!(bitstream.frame_type(), FrameType::IDR | FrameType::I);
        s.annex_b.clear();
        bitstream.write_vec(&mut s.annex_b);
        if s.annex_b.is_empty() {
            return Err(err(format!("the encoder dropped frame {}", frame.index)));
        }
        let pts = frame.index as f64 / s.fps;
        s.muxer
            .write_video(pts, &s.annex_b, key)
            .map_err(|e| err(format!("frame {}: {e}", frame.index)))
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        let mut s = self
            .stream
            .take()
            .ok_or_else(|| err("finish before begin()"))?;
        s.muxer.finish_in_place().map_err(err)?;
        let mut w = s.muxer.into_writer();
        w.commit()
            .map_err(|e| err(format!("writing the output: {e}")))
    }
}
