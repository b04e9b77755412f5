//! Starting streams and driving sessions, the same for gRPC and WebSocket: look the avatar up,
//! take a stream slot, synthesise off the async threads, and turn session commands into
//! [`Control`]s for the stream task.

use std::sync::Arc;
use std::time::Instant;

use signcast_proto::v1::{self, session_command::Command};
use tokio::sync::mpsc;

use super::App;
use super::animate::animate;
use super::errors::{ApiError, Kind};
use super::registry::AvatarEntry;
use super::streaming::{self, Control, Options, Phase, Slot, Spec};
use super::wire::Synthesized;

/// Synthesise `sigml` for `avatar` on a blocking thread, within the request timeout, keyed at
/// `fps` (the rate the clip will be sampled at: then every frame reads a key).
pub async fn synthesize(
    app: &App,
    avatar: &Arc<AvatarEntry>,
    sigml: String,
    fps: f32,
) -> Result<Synthesized, ApiError> {
    if sigml.len() > app.limits.max_sigml_bytes {
        return Err(ApiError::new(
            Kind::TooLarge,
            "too_large",
            format!(
                "the SiGML document is {} bytes, more than the limit of {}",
                sigml.len(),
                app.limits.max_sigml_bytes
            ),
        ));
    }
    let limits = app.limits;
    let entry = avatar.clone();
    let started = Instant::now();
    let job = tokio::task::spawn_blocking(move || animate(&entry, sigml.as_bytes(), &limits, fps));
    let result = tokio::time::timeout(app.limits.request_timeout, job)
        .await
        .map_err(|_| {
            ApiError::new(
                Kind::Timeout,
                "timeout",
                "synthesis took longer than the request timeout",
            )
        })?
        .map_err(|e| ApiError::internal(format!("synthesis task failed: {e}")))?;
    app.metrics
        .synthesis_seconds
        .observe(started.elapsed().as_secs_f64());
    let animated = result?;
    Ok(Synthesized {
        clip: Arc::new(animated.clip),
        warnings: animated.warnings.into(),
    })
}

pub fn find_avatar(app: &App, name: &str) -> Result<Arc<AvatarEntry>, ApiError> {
    app.registry
        .snapshot()
        .get(name)
        .cloned()
        .ok_or_else(|| ApiError::unknown_avatar(name))
}

/// A stream slot, or RESOURCE_EXHAUSTED / UNAVAILABLE.
pub fn take_slot(app: &App) -> Result<Slot, ApiError> {
    if *app.phase.borrow() != Phase::Running {
        return Err(ApiError::new(
            Kind::Unavailable,
            "shutting_down",
            "the server is shutting down",
        ));
    }
    let permit = app.streams.clone().try_acquire_owned().map_err(|_| {
        ApiError::new(
            Kind::Exhausted,
            "too_many_streams",
            format!(
                "all {} stream slots are in use; try again later",
                app.limits.max_streams
            ),
        )
    })?;
    Ok(Slot::new(permit, app.metrics.clone()))
}

/// A one-shot stream: the whole document, then `end`.
pub async fn start_stream(
    app: &App,
    req: v1::StreamRequest,
) -> Result<mpsc::Receiver<v1::StreamEvent>, ApiError> {
    let options = Options::from_proto(req.options.as_ref())?;
    let avatar = find_avatar(app, &req.avatar)?;
    let slot = take_slot(app)?;
    let clip = synthesize(app, &avatar, req.sigml, options.fps).await?;
    let spec = Spec {
        header: streaming::header_for(&avatar, &options),
        options,
        clips: vec![clip],
        close_when_idle: true,
        metrics: app.metrics.clone(),
        phase: app.phase.clone(),
        slot,
    };
    Ok(streaming::spawn(spec, None))
}

/// A live session: events back on the returned receiver; feed commands with [`Session::command`].
#[derive(Debug)]
pub struct Session {
    app: App,
    avatar: Arc<AvatarEntry>,
    /// The stream's frame rate, which enqueued documents are keyed at.
    fps: f32,
    control: mpsc::Sender<Control>,
}

impl Session {
    /// Start from the first command, which must be `start`.
    pub async fn start(
        app: &App,
        first: v1::SessionCommand,
    ) -> Result<(Session, mpsc::Receiver<v1::StreamEvent>), ApiError> {
        let Some(Command::Start(start)) = first.command else {
            return Err(ApiError::invalid(
                "the first session command must be `start`",
            ));
        };
        let options = Options::from_proto(start.options.as_ref())?;
        let avatar = find_avatar(app, &start.avatar)?;
        let slot = take_slot(app)?;
        let clips = if start.sigml.is_empty() {
            Vec::new()
        } else {
            vec![synthesize(app, &avatar, start.sigml, options.fps).await?]
        };
        let (control, control_rx) = mpsc::channel(32);
        let spec_fps = options.fps;
        let spec = Spec {
            header: streaming::header_for(&avatar, &options),
            options,
            clips,
            close_when_idle: start.close_when_idle,
            metrics: app.metrics.clone(),
            phase: app.phase.clone(),
            slot,
        };
        let events = streaming::spawn(spec, Some(control_rx));
        Ok((
            Session {
                app: app.clone(),
                avatar,
                fps: spec_fps,
                control,
            },
            events,
        ))
    }

    /// Report an error in the stream, in order with its events.
    pub async fn report(&self, e: ApiError) -> Result<(), ()> {
        self.control.send(Control::Error(e)).await.map_err(|_| ())
    }

    /// Apply one command; Err when the stream task is gone.
    pub async fn command(&self, cmd: v1::SessionCommand) -> Result<(), ()> {
        let control = match cmd.command {
            None => Control::Error(ApiError::invalid("empty session command")),
            Some(Command::Start(_)) => {
                Control::Error(ApiError::invalid("the session has already started"))
            }
            Some(Command::Enqueue(e)) => {
                if *self.app.phase.borrow() != Phase::Running {
                    Control::Error(ApiError::new(
                        Kind::Unavailable,
                        "shutting_down",
                        "the server is shutting down",
                    ))
                } else {
                    match synthesize(&self.app, &self.avatar, e.sigml, self.fps).await {
                        Ok(clip) => Control::Enqueue(clip),
                        Err(e) => Control::Error(e),
                    }
                }
            }
            Some(Command::Interrupt(_)) => Control::Interrupt,
            Some(Command::Pause(_)) => Control::Pause,
            Some(Command::Resume(_)) => Control::Resume,
            Some(Command::Seek(s)) => {
                if s.time.is_finite() {
                    Control::Seek(s.time)
                } else {
                    Control::Error(ApiError::invalid("seek time must be a number"))
                }
            }
            Some(Command::Speed(s)) => match streaming::check_speed(s.speed) {
                Ok(v) => Control::Speed(v),
                Err(e) => Control::Error(e),
            },
        };
        self.control.send(control).await.map_err(|_| ())
    }
}
