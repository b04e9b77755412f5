//! `signcast serve`: the animation service. HTTP/JSON and WebSocket with axum, gRPC with tonic,
//! over one shared, immutable avatar registry.
//!
//! - [`config`]: flags, env vars, TOML file; [`registry`]: avatars, reload;
//! - [`animate`]: SiGML → Clip within limits; [`wire`]: clips as protobuf frames;
//! - [`streaming`]: one task per stream, pacing and backpressure; [`session`]: commands;
//! - [`http`], [`websocket`], [`grpc`]: the transports; [`metrics`], [`errors`];
//! - [`render`]: the render worker pool; [`viewer`]: the browser viewer at `/`.

pub mod animate;
pub mod config;
pub mod errors;
pub mod grpc;
pub mod http;
pub mod metrics;
pub mod registry;
pub mod render;
pub mod session;
pub mod streaming;
pub mod viewer;
pub mod websocket;
pub mod wire;

use std::io::Write as _;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use anyhow::Context;
use axum::serve::ListenerExt;
use tokio::net::TcpListener;
use tokio::sync::{Semaphore, watch};

pub use config::ServeArgs;
use config::{Config, Limits};
use metrics::Metrics;
use registry::{Registry, Shared};
use streaming::Phase;

/// State shared by every request.
#[derive(Debug)]
pub struct AppState {
    pub registry: Shared,
    pub limits: Limits,
    pub metrics: Arc<Metrics>,
    pub streams: Arc<Semaphore>,
    pub phase: watch::Receiver<Phase>,
    pub admin_keys: Vec<String>,
    /// Offline renders (MP4, PNG frames) on their own threads.
    pub renders: render::RenderPool,
}

pub type App = Arc<AppState>;

impl AppState {
    /// Whether `key` is one of the admin keys (compared in constant time per key).
    pub fn is_admin(&self, key: &str) -> bool {
        self.admin_keys.iter().fold(false, |found, k| {
            found | constant_time_eq(k.as_bytes(), key.as_bytes())
        })
    }

    /// Reload the avatar folders; the old registry stays if loading fails.
    pub fn reload(&self) -> anyhow::Result<usize> {
        let fresh = self.registry.reload()?;
        tracing::info!("avatar registry reloaded: {} avatars", fresh.avatars.len());
        Ok(fresh.avatars.len())
    }
}

fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// Run the service until SIGTERM or Ctrl-C.
pub fn run(args: ServeArgs) -> anyhow::Result<ExitCode> {
    let config = Config::resolve(args)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("starting the async runtime")?;
    runtime.block_on(serve(config))?;
    Ok(ExitCode::SUCCESS)
}

async fn serve(config: Config) -> anyhow::Result<()> {
    let dirs = config.avatar_dirs.clone();
    let registry = tokio::task::spawn_blocking(move || Registry::load(&dirs)).await??;
    let names: Vec<String> = registry.avatars.keys().cloned().collect();
    let (phase_tx, phase_rx) = watch::channel(Phase::Running);
    let app: App = Arc::new(AppState {
        registry: Shared::new(registry, config.avatar_dirs.clone()),
        limits: config.limits,
        metrics: Arc::new(Metrics::default()),
        streams: Arc::new(Semaphore::new(config.limits.max_streams)),
        phase: phase_rx.clone(),
        admin_keys: config.admin_keys.clone(),
        renders: render::RenderPool::new(config.render_workers, config.render_queue)
            .context("starting the render workers")?,
    });

    let http_listener = TcpListener::bind(config.http)
        .await
        .with_context(|| format!("binding HTTP address {}", config.http))?;
    let grpc_listener = TcpListener::bind(config.grpc)
        .await
        .with_context(|| format!("binding gRPC address {}", config.grpc))?;
    let http_addr = http_listener.local_addr()?;
    let grpc_addr = grpc_listener.local_addr()?;
    // One parseable line on stdout, for scripts and tests that start on port 0.
    println!(
        "signcast serve: http={http_addr} grpc={grpc_addr} avatars={}",
        names.join(",")
    );
    let _ = std::io::stdout().flush();
    tracing::info!(
        "serving {} avatars on http://{http_addr} and grpc://{grpc_addr}",
        names.len()
    );

    let draining = |mut rx: watch::Receiver<Phase>| async move {
        let _ = rx.wait_for(|p| *p != Phase::Running).await;
    };
    let router = http::router(app.clone());
    let http_server = tokio::spawn(
        axum::serve(
            http_listener.tap_io(|tcp| {
                // Frames are small and time-critical: no Nagle delay.
                let _ = tcp.set_nodelay(true);
            }),
            router,
        )
        .with_graceful_shutdown(draining(phase_rx.clone()))
        .into_future(),
    );
    let grpc_server = tokio::spawn(grpc::serve(
        app.clone(),
        grpc_listener,
        draining(phase_rx.clone()),
    ));
    tokio::spawn(reload_on_hangup(app.clone()));

    wait_for_shutdown_signal().await;
    tracing::info!(
        "shutting down: no new connections; {} streams may run for {:?}",
        app.metrics.active_streams.load(Ordering::Relaxed),
        config.shutdown_grace
    );
    let _ = phase_tx.send(Phase::Draining);
    let deadline = tokio::time::Instant::now() + config.shutdown_grace;
    while app.metrics.active_streams.load(Ordering::Relaxed) > 0
        && tokio::time::Instant::now() < deadline
    {
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let _ = phase_tx.send(Phase::Stop);
    let stop_deadline = tokio::time::Instant::now() + Duration::from_secs(2);
    while app.metrics.active_streams.load(Ordering::Relaxed) > 0
        && tokio::time::Instant::now() < stop_deadline
    {
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let http_done = async { http_server.await.map(|r| r.map_err(|e| e.to_string())) };
    let grpc_done = async { grpc_server.await.map(|r| r.map_err(|e| e.to_string())) };
    for (name, server) in [
        (
            "HTTP",
            Box::pin(http_done) as std::pin::Pin<Box<dyn Future<Output = _> + Send>>,
        ),
        ("gRPC", Box::pin(grpc_done)),
    ] {
        match tokio::time::timeout(Duration::from_secs(2), server).await {
            Ok(Ok(Ok(()))) => {}
            Ok(Ok(Err(e))) => tracing::warn!("{name} server: {e}"),
            Ok(Err(e)) => tracing::warn!("{name} server task: {e}"),
            Err(_) => {
                tracing::warn!("{name} server: connections still open after the deadline; closing")
            }
        }
    }
    tracing::info!("stopped");
    Ok(())
}

async fn wait_for_shutdown_signal() {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {}
        _ = term => {}
    }
}

async fn reload_on_hangup(app: App) {
    #[cfg(unix)]
    {
        let Ok(mut hup) = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::hangup())
        else {
            return;
        };
        while hup.recv().await.is_some() {
            let app = app.clone();
            match tokio::task::spawn_blocking(move || app.reload()).await {
                Ok(Ok(n)) => tracing::info!("SIGHUP: {n} avatars loaded"),
                Ok(Err(e)) => {
                    tracing::error!("SIGHUP: reload failed, keeping the old avatars: {e:#}")
                }
                Err(e) => tracing::error!("SIGHUP: reload task failed: {e}"),
            }
        }
    }
    #[cfg(not(unix))]
    let _ = app;
}
