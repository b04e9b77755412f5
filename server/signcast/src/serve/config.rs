//! Service configuration: command-line flags, `SIGNCAST_*` environment variables and an
//! optional TOML file, in that order of precedence, over built-in defaults.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use serde::Deserialize;

/// `signcast serve` flags. Every flag also reads an environment variable; a value missing from
/// both comes from `--config FILE` (same names, snake_case), then from the defaults.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ServeArgs {
    /// TOML file with any of the settings below (keys in snake_case, e.g. `max_streams = 500`).
    #[arg(long, env = "SIGNCAST_CONFIG")]
    pub config: Option<PathBuf>,
    /// HTTP/WebSocket listen address [default: 127.0.0.1:8080].
    #[arg(long, env = "SIGNCAST_HTTP")]
    pub http: Option<SocketAddr>,
    /// gRPC listen address [default: 127.0.0.1:50051].
    #[arg(long, env = "SIGNCAST_GRPC")]
    pub grpc: Option<SocketAddr>,
    /// A folder of avatar folders (plus COMMON/); repeatable. Default: the repository's
    /// avatars/ folder.
    #[arg(long = "avatars", env = "SIGNCAST_AVATARS", value_delimiter = ',')]
    pub avatars: Vec<PathBuf>,
    /// Largest SiGML document accepted, bytes [default: 1048576].
    #[arg(long, env = "SIGNCAST_MAX_SIGML_BYTES")]
    pub max_sigml_bytes: Option<usize>,
    /// Most signs in one document [default: 200].
    #[arg(long, env = "SIGNCAST_MAX_SIGNS")]
    pub max_signs: Option<usize>,
    /// Longest clip synthesised, seconds [default: 600].
    #[arg(long, env = "SIGNCAST_MAX_CLIP_SECONDS")]
    pub max_clip_seconds: Option<f32>,
    /// Most concurrent streams (WebSocket and gRPC together) [default: 4096].
    #[arg(long, env = "SIGNCAST_MAX_STREAMS")]
    pub max_streams: Option<usize>,
    /// Timeout of one request (not of a stream once started), seconds [default: 30].
    #[arg(long, env = "SIGNCAST_REQUEST_TIMEOUT")]
    pub request_timeout: Option<f64>,
    /// How long running streams may go on after SIGTERM/Ctrl-C, seconds [default: 10].
    #[arg(long, env = "SIGNCAST_SHUTDOWN_GRACE")]
    pub shutdown_grace: Option<f64>,
    /// Bearer keys accepted on /v1/admin/*; repeatable or comma-separated. None: admin is off.
    #[arg(
        long = "admin-key",
        env = "SIGNCAST_ADMIN_KEYS",
        value_delimiter = ',',
        hide_env_values = true
    )]
    pub admin_keys: Vec<String>,
    /// Threads rendering video (POST /v1/render, Render), each with its own GPU context
    /// [default: 1].
    #[arg(long, env = "SIGNCAST_RENDER_WORKERS")]
    pub render_workers: Option<usize>,
    /// Renders that may wait for a worker; more are refused with 429 / RESOURCE_EXHAUSTED
    /// [default: 4].
    #[arg(long, env = "SIGNCAST_RENDER_QUEUE")]
    pub render_queue: Option<usize>,
}

/// The TOML file: the same settings as the flags.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileConfig {
    http: Option<SocketAddr>,
    grpc: Option<SocketAddr>,
    avatars: Option<Vec<PathBuf>>,
    max_sigml_bytes: Option<usize>,
    max_signs: Option<usize>,
    max_clip_seconds: Option<f32>,
    max_streams: Option<usize>,
    request_timeout: Option<f64>,
    shutdown_grace: Option<f64>,
    admin_keys: Option<Vec<String>>,
    render_workers: Option<usize>,
    render_queue: Option<usize>,
}

/// Limits that keep one request from hurting the others.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub max_sigml_bytes: usize,
    pub max_signs: usize,
    pub max_clip_seconds: f32,
    pub max_streams: usize,
    pub request_timeout: Duration,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_sigml_bytes: 1 << 20,
            max_signs: 200,
            max_clip_seconds: 600.0,
            max_streams: 4096,
            request_timeout: Duration::from_secs(30),
        }
    }
}

/// The resolved configuration.
#[derive(Debug, Clone)]
pub struct Config {
    pub http: SocketAddr,
    pub grpc: SocketAddr,
    pub avatar_dirs: Vec<PathBuf>,
    pub limits: Limits,
    pub shutdown_grace: Duration,
    pub admin_keys: Vec<String>,
    pub render_workers: usize,
    pub render_queue: usize,
}

impl Config {
    /// Merge flags/env over the file over the defaults, and check the values.
    pub fn resolve(args: ServeArgs) -> anyhow::Result<Config> {
        let file = match &args.config {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("reading config file {}", path.display()))?;
                toml::from_str::<FileConfig>(&text)
                    .with_context(|| format!("config file {}", path.display()))?
            }
            None => FileConfig::default(),
        };
        let d = Limits::default();
        let limits = Limits {
            max_sigml_bytes: args
                .max_sigml_bytes
                .or(file.max_sigml_bytes)
                .unwrap_or(d.max_sigml_bytes),
            max_signs: args.max_signs.or(file.max_signs).unwrap_or(d.max_signs),
            max_clip_seconds: args
                .max_clip_seconds
                .or(file.max_clip_seconds)
                .unwrap_or(d.max_clip_seconds),
            max_streams: args
                .max_streams
                .or(file.max_streams)
                .unwrap_or(d.max_streams),
            request_timeout: seconds(
                "request_timeout",
                args.request_timeout.or(file.request_timeout),
                d.request_timeout,
            )?,
        };
        anyhow::ensure!(
            limits.max_sigml_bytes > 0,
            "max_sigml_bytes must be positive"
        );
        anyhow::ensure!(limits.max_signs > 0, "max_signs must be positive");
        anyhow::ensure!(
            limits.max_clip_seconds.is_finite() && limits.max_clip_seconds > 0.0,
            "max_clip_seconds must be a positive number"
        );
        let avatar_dirs = if !args.avatars.is_empty() {
            args.avatars
        } else if let Some(dirs) = file.avatars {
            dirs
        } else {
            vec![crate::avatars::default_avatar_dir()?]
        };
        let admin_keys: Vec<String> = if args.admin_keys.is_empty() {
            file.admin_keys.unwrap_or_default()
        } else {
            args.admin_keys
        };
        anyhow::ensure!(
            admin_keys.iter().all(|k| k.len() >= 8),
            "admin keys must be at least 8 characters long"
        );
        Ok(Config {
            http: args
                .http
                .or(file.http)
                .unwrap_or_else(|| ([127, 0, 0, 1], 8080).into()),
            grpc: args
                .grpc
                .or(file.grpc)
                .unwrap_or_else(|| ([127, 0, 0, 1], 50051).into()),
            avatar_dirs,
            limits,
            shutdown_grace: seconds(
                "shutdown_grace",
                args.shutdown_grace.or(file.shutdown_grace),
                Duration::from_secs(10),
            )?,
            admin_keys,
            render_workers: args
                .render_workers
                .or(file.render_workers)
                .unwrap_or(1)
                .max(1),
            render_queue: args.render_queue.or(file.render_queue).unwrap_or(4),
        })
    }
}

fn seconds(name: &str, value: Option<f64>, default: Duration) -> anyhow::Result<Duration> {
    match value {
        None => Ok(default),
        Some(s) => Duration::try_from_secs_f64(s).map_err(|_| {
            anyhow::anyhow!("{name} must be a non-negative number of seconds, got {s}")
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_override_the_file_which_overrides_defaults() {
        let dir = std::env::temp_dir().join(format!("signcast-config-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("serve.toml");
        std::fs::write(
            &file,
            "http = \"127.0.0.1:9000\"\nmax_streams = 7\nmax_signs = 3\navatars = [\"/x\"]\n",
        )
        .unwrap();
        let args = ServeArgs {
            config: Some(file.clone()),
            max_signs: Some(5),
            ..ServeArgs::default()
        };
        let c = Config::resolve(args).unwrap();
        assert_eq!(c.http, "127.0.0.1:9000".parse().unwrap());
        assert_eq!(c.grpc, "127.0.0.1:50051".parse().unwrap());
        assert_eq!(c.limits.max_streams, 7);
        assert_eq!(c.limits.max_signs, 5);
        assert_eq!(c.avatar_dirs, vec![PathBuf::from("/x")]);
        std::fs::write(&file, "htp = \"1\"\n").unwrap();
        let err = Config::resolve(ServeArgs {
            config: Some(file),
            ..ServeArgs::default()
        });
        assert!(format!("{:#}", err.unwrap_err()).contains("htp"));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn rejects_bad_values() {
        let bad = ServeArgs {
            avatars: vec!["/x".into()],
            request_timeout: Some(-1.0),
            ..ServeArgs::default()
        };
        assert!(Config::resolve(bad).is_err());
        let short_key = ServeArgs {
            avatars: vec!["/x".into()],
            admin_keys: vec!["abc".into()],
            ..ServeArgs::default()
        };
        assert!(Config::resolve(short_key).is_err());
    }
}
