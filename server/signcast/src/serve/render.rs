//! Offline rendering for the service (`POST /v1/render`, the `Render` RPC): a bounded pool of
//! dedicated OS threads, each owning a [`Renderer`] opened on its first job, fed through a
//! queue with a fixed number of places. Renders never run on the async threads, so streams
//! keep their pace while a render runs; a full pool answers 429 / RESOURCE_EXHAUSTED at once.

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError, mpsc as std_mpsc};

use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use signcast_clip::Clip;
use signcast_proto::v1;
use signcast_render::{
    Camera, CameraPreset, FrameImage, FrameSink, Mp4Sink, RenderError, RenderModel, RenderOptions,
    RenderSettings, Renderer, TarPngSink, VideoInfo, encode_png,
};
use tokio::sync::mpsc;

use super::App;
use super::errors::{ApiError, Kind};
use super::registry::AvatarEntry;
use super::session::{find_avatar, synthesize};
use super::streaming::check_fps;

/// Frame size when the request leaves it out.
const DEFAULT_SIZE: (u32, u32) = (640, 360);
/// Largest side accepted.
const MAX_SIDE: u32 = 3840;
/// Most frames in one render (10 minutes at 25 fps): the output is held in memory.
const MAX_FRAMES: usize = 15_000;
/// MP4 bytes per gRPC chunk.
const CHUNK_BYTES: usize = 256 * 1024;

/// What a render produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// H.264 in MP4, one piece.
    Mp4,
    /// A tar of `frame_00000.png` …, one piece.
    Tar,
    /// One PNG per piece, sent as each frame is drawn.
    Png,
}

/// A piece of output: a whole file (MP4, tar) or one frame (PNG).
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub data: Vec<u8>,
    pub frame: u32,
    pub last: bool,
}

type Reply = mpsc::Sender<Result<Piece, ApiError>>;

/// One render: who, what, how.
#[derive(Debug)]
pub struct Job {
    pub avatar: Arc<AvatarEntry>,
    pub clip: Arc<Clip>,
    pub settings: RenderSettings,
    pub format: Format,
}

/// A place in the pool (running or queued), given back when dropped.
#[derive(Debug)]
pub struct Ticket {
    admitted: Arc<AtomicUsize>,
}

impl Drop for Ticket {
    fn drop(&mut self) {
        self.admitted.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Render models by avatar name, with the registry entry they were built from (a reload
/// replaces the entry, which rebuilds the model).
type ModelCache = Mutex<HashMap<String, (Arc<AvatarEntry>, Arc<RenderModel>)>>;

/// The worker pool.
#[derive(Debug)]
pub struct RenderPool {
    jobs: std_mpsc::Sender<(Job, Ticket, Reply)>,
    admitted: Arc<AtomicUsize>,
    workers: usize,
    queue: usize,
}

impl RenderPool {
    /// Start `workers` threads (at least one) with `queue` waiting places.
    pub fn new(workers: usize, queue: usize) -> std::io::Result<RenderPool> {
        let workers = workers.max(1);
        let (tx, rx) = std_mpsc::channel::<(Job, Ticket, Reply)>();
        let rx = Arc::new(Mutex::new(rx));
        let models: Arc<ModelCache> = Arc::default();
        for i in 0..workers {
            let rx = rx.clone();
            let models = models.clone();
            std::thread::Builder::new()
                .name(format!("render-{i}"))
                .spawn(move || worker(&rx, &models))?;
        }
        Ok(RenderPool {
            jobs: tx,
            admitted: Arc::new(AtomicUsize::new(0)),
            workers,
            queue,
        })
    }

    /// A place for one more render, or RESOURCE_EXHAUSTED when every worker is busy and the
    /// queue is full.
    pub fn admit(&self) -> Result<Ticket, ApiError> {
        let limit = self.workers + self.queue;
        self.admitted
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |n| {
                (n < limit).then_some(n + 1)
            })
            .map_err(|_| {
                ApiError::new(
                    Kind::Exhausted,
                    "render_queue_full",
                    format!(
                        "all {} render workers are busy and {} renders are waiting; try again later",
                        self.workers, self.queue
                    ),
                )
            })?;
        Ok(Ticket {
            admitted: self.admitted.clone(),
        })
    }

    /// Renders running or waiting now.
    pub fn admitted(&self) -> usize {
        self.admitted.load(Ordering::Acquire)
    }

    /// Queue `job`; its output arrives on the receiver. Dropping the receiver cancels the
    /// render at its next frame.
    pub fn submit(&self, ticket: Ticket, job: Job) -> mpsc::Receiver<Result<Piece, ApiError>> {
        let (tx, rx) = mpsc::channel(8);
        if let Err(std_mpsc::SendError((_, _, tx))) = self.jobs.send((job, ticket, tx)) {
            let _ = tx.try_send(Err(ApiError::internal("the render workers have stopped")));
        }
        rx
    }
}

fn worker(rx: &Mutex<std_mpsc::Receiver<(Job, Ticket, Reply)>>, models: &ModelCache) {
    let mut renderer: Option<Renderer> = None;
    loop {
        let next = rx.lock().unwrap_or_else(PoisonError::into_inner).recv();
        let Ok((job, ticket, reply)) = next else {
            return;
        };
        // The place is given back before the last piece goes out: a client that has its
        // answer and asks again at once must find it free.
        let mut ticket = Some(ticket);
        if let Err(e) = run(&job, &mut renderer, models, &reply, &mut ticket) {
            ticket.take();
            let _ = reply.blocking_send(Err(e));
        }
    }
}

fn run(
    job: &Job,
    renderer: &mut Option<Renderer>,
    models: &ModelCache,
    reply: &Reply,
    ticket: &mut Option<Ticket>,
) -> Result<(), ApiError> {
    let model = model_for(&job.avatar, models)?;
    let renderer = match renderer {
        Some(r) => r,
        None => renderer.insert(Renderer::new(&RenderOptions::default()).map_err(render_error)?),
    };
    match job.format {
        Format::Mp4 | Format::Tar => {
            let mut out = Vec::new();
            {
                let inner: Box<dyn FrameSink> = match job.format {
                    Format::Mp4 => Box::new(Mp4Sink::new(&mut out)),
                    _ => Box::new(TarPngSink::new(&mut out)),
                };
                let mut sink = Cancellable { inner, reply };
                renderer
                    .render_clip(&model, &job.clip, &job.settings, &mut sink)
                    .map_err(render_error)?;
            }
            ticket.take();
            let _ = reply.blocking_send(Ok(Piece {
                data: out,
                frame: 0,
                last: true,
            }));
        }
        Format::Png => {
            let mut sink = PngChunks {
                reply,
                ticket,
                info: None,
                png: Vec::new(),
            };
            renderer
                .render_clip(&model, &job.clip, &job.settings, &mut sink)
                .map_err(render_error)?;
        }
    }
    Ok(())
}

/// The avatar's render model, built once per registry entry.
fn model_for(avatar: &Arc<AvatarEntry>, models: &ModelCache) -> Result<Arc<RenderModel>, ApiError> {
    {
        let cache = models.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((entry, model)) = cache.get(&avatar.name)
            && Arc::ptr_eq(entry, avatar)
        {
            return Ok(model.clone());
        }
    }
    let unrenderable = |why: String| ApiError::new(Kind::Internal, "avatar_unrenderable", why);
    let glb = avatar.glb().map_err(unrenderable)?;
    let model = Arc::new(
        RenderModel::from_glb(&glb)
            .map_err(|e| unrenderable(format!("avatar {:?}: {e}", avatar.name)))?,
    );
    models
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .insert(avatar.name.clone(), (avatar.clone(), model.clone()));
    Ok(model)
}

fn render_error(e: RenderError) -> ApiError {
    let message = e.to_string();
    match e {
        RenderError::NoGpu(_) => ApiError::new(Kind::Unavailable, "no_gpu", message),
        RenderError::Settings(_) => {
            ApiError::new(Kind::InvalidArgument, "invalid_render_settings", message)
        }
        RenderError::Model(_) => ApiError::new(Kind::Internal, "avatar_unrenderable", message),
        _ => ApiError::new(Kind::Internal, "render_failed", message),
    }
}

fn cancelled() -> RenderError {
    RenderError::Gpu("the client went away; render cancelled".into())
}

/// Stops the render when nobody waits for it any more.
struct Cancellable<'a> {
    inner: Box<dyn FrameSink + 'a>,
    reply: &'a Reply,
}

impl FrameSink for Cancellable<'_> {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        self.inner.begin(info)
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        if self.reply.is_closed() {
            return Err(cancelled());
        }
        self.inner.frame(frame)
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        self.inner.finish()
    }
}

/// Sends each frame as a PNG as soon as it is drawn.
struct PngChunks<'a> {
    reply: &'a Reply,
    /// Given back just before the last frame is sent.
    ticket: &'a mut Option<Ticket>,
    info: Option<VideoInfo>,
    png: Vec<u8>,
}

impl FrameSink for PngChunks<'_> {
    fn begin(&mut self, info: &VideoInfo) -> Result<(), RenderError> {
        self.info = Some(*info);
        Ok(())
    }

    fn frame(&mut self, frame: &FrameImage<'_>) -> Result<(), RenderError> {
        let info = self.info.ok_or_else(|| RenderError::Encode {
            format: "png",
            message: "frame before begin()".into(),
        })?;
        self.png.clear();
        encode_png(
            &mut self.png,
            frame.width,
            frame.height,
            frame.rgba,
            info.transparent,
        )
        .map_err(|e| RenderError::Encode {
            format: "png",
            message: e.to_string(),
        })?;
        let piece = Piece {
            data: std::mem::take(&mut self.png),
            frame: u32::try_from(frame.index).unwrap_or(u32::MAX),
            last: frame.index + 1 >= info.frame_count,
        };
        if piece.last {
            self.ticket.take();
        }
        self.reply.blocking_send(Ok(piece)).map_err(|_| cancelled())
    }

    fn finish(&mut self) -> Result<(), RenderError> {
        Ok(())
    }
}

/// A render request, the same for HTTP and gRPC.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderBody {
    pub avatar: String,
    pub sigml: String,
    #[serde(default)]
    pub fps: Option<f32>,
    #[serde(default)]
    pub width: Option<u32>,
    #[serde(default)]
    pub height: Option<u32>,
    /// upper-body (default), face, full-body.
    #[serde(default)]
    pub camera: Option<String>,
    /// mp4 (default) or tar (PNG frames).
    #[serde(default)]
    pub format: Option<String>,
}

/// Check the request, take a place in the pool, synthesise, and queue the render.
async fn start(
    app: &App,
    body: RenderBody,
    format: Format,
) -> Result<mpsc::Receiver<Result<Piece, ApiError>>, ApiError> {
    let fps = check_fps(body.fps.unwrap_or(0.0))?;
    let side = |v: Option<u32>, default: u32, what: &str| match v {
        None | Some(0) => Ok(default),
        Some(n) if (16..=MAX_SIDE).contains(&n) => Ok(n),
        Some(n) => Err(ApiError::invalid(format!(
            "{what} must be from 16 to {MAX_SIDE} pixels, got {n}"
        ))),
    };
    let width = side(body.width, DEFAULT_SIZE.0, "width")?;
    let height = side(body.height, DEFAULT_SIZE.1, "height")?;
    if format == Format::Mp4 && (width % 2 != 0 || height % 2 != 0) {
        return Err(ApiError::invalid(format!(
            "MP4 (H.264) needs an even width and height, got {width}x{height}"
        )));
    }
    let camera = match body.camera.as_deref() {
        None | Some("") => CameraPreset::UpperBody,
        Some(c) => c.parse::<CameraPreset>().map_err(|_| {
            ApiError::invalid(format!(
                "unknown camera {c:?} (upper-body, face or full-body)"
            ))
        })?,
    };
    let avatar = find_avatar(app, &body.avatar)?;
    // Refuse before synthesis: a full pool costs the caller nothing.
    let ticket = app.renders.admit()?;
    let clip = synthesize(app, &avatar, body.sigml, fps).await?.clip;
    let frames = (f64::from(clip.duration) * f64::from(fps)).ceil();
    if frames > MAX_FRAMES as f64 {
        return Err(ApiError::new(
            Kind::TooLarge,
            "render_too_long",
            format!("the render would have {frames} frames, more than the limit of {MAX_FRAMES}"),
        ));
    }
    let mut settings = RenderSettings::new(width, height, fps);
    settings.camera = Camera::Preset(camera);
    Ok(app.renders.submit(
        ticket,
        Job {
            avatar,
            clip,
            settings,
            format,
        },
    ))
}

/// `POST /v1/render`: the whole file, `video/mp4` or `application/x-tar` (PNG frames).
pub async fn http(app: &App, body: RenderBody) -> Result<Response, ApiError> {
    let (format, mime) = match body.format.as_deref() {
        None | Some("mp4") => (Format::Mp4, "video/mp4"),
        Some("tar") => (Format::Tar, "application/x-tar"),
        Some(other) => {
            return Err(ApiError::invalid(format!(
                "unknown format {other:?} (mp4 or tar)"
            )));
        }
    };
    let mut rx = start(app, body, format).await?;
    match rx.recv().await {
        Some(Ok(piece)) => Ok(([(header::CONTENT_TYPE, mime)], piece.data).into_response()),
        Some(Err(e)) => Err(e),
        None => Err(ApiError::internal("the render ended without output")),
    }
}

/// The `Render` RPC: MP4 in consecutive chunks, or one PNG per chunk. Errors found before
/// the first chunk (no GPU, bad settings) are the call's status.
pub async fn grpc(
    app: &App,
    req: v1::RenderRequest,
) -> Result<mpsc::Receiver<Result<v1::RenderChunk, ApiError>>, ApiError> {
    let format = match v1::RenderFormat::try_from(req.format) {
        Ok(v1::RenderFormat::Mp4) => Format::Mp4,
        Ok(v1::RenderFormat::Png) => Format::Png,
        Err(_) => {
            return Err(ApiError::invalid(format!(
                "unknown render format {}",
                req.format
            )));
        }
    };
    let body = RenderBody {
        avatar: req.avatar,
        sigml: req.sigml,
        fps: Some(req.fps),
        width: Some(req.width),
        height: Some(req.height),
        camera: Some(req.camera),
        format: None,
    };
    let mut rx = start(app, body, format).await?;
    let first = match rx.recv().await {
        Some(Ok(piece)) => piece,
        Some(Err(e)) => return Err(e),
        None => return Err(ApiError::internal("the render ended without output")),
    };
    let (tx, out) = mpsc::channel(8);
    tokio::spawn(async move {
        let mut piece = Some(Ok(first));
        while let Some(p) = piece {
            let sent = match p {
                Ok(p) if format == Format::Mp4 => send_mp4(&tx, p.data).await,
                Ok(p) => tx
                    .send(Ok(v1::RenderChunk {
                        data: p.data,
                        frame: p.frame,
                        last: p.last,
                    }))
                    .await
                    .is_ok(),
                Err(e) => tx.send(Err(e)).await.is_ok(),
            };
            if !sent {
                return;
            }
            piece = rx.recv().await;
        }
    });
    Ok(out)
}

async fn send_mp4(tx: &mpsc::Sender<Result<v1::RenderChunk, ApiError>>, data: Vec<u8>) -> bool {
    let count = data.len().div_ceil(CHUNK_BYTES).max(1);
    for (i, chunk) in data.chunks(CHUNK_BYTES).enumerate() {
        let msg = v1::RenderChunk {
            data: chunk.to_vec(),
            frame: 0,
            last: i + 1 == count,
        };
        if tx.send(Ok(msg)).await.is_err() {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pool_admits_workers_plus_queue_and_frees_places() {
        let pool = RenderPool::new(1, 1).unwrap();
        let a = pool.admit().unwrap();
        let b = pool.admit().unwrap();
        let full = pool.admit().unwrap_err();
        assert_eq!(full.kind, Kind::Exhausted);
        assert_eq!(full.code, "render_queue_full");
        drop(a);
        let c = pool.admit().unwrap();
        drop((b, c));
        assert_eq!(pool.admitted.load(Ordering::Acquire), 0);
    }
}
