//! `signcast bench serve`: drives a real server on loopback and prints what it measured.
//!
//! (a) animate requests/s for a typical sign; (b) the largest number of concurrent paced
//! WebSocket streams at 25 fps whose p99 frame lateness stays within 20 ms; (c) first-frame
//! latency of a stream, p50/p99, unloaded; (d) server memory per idle stream. The server is a
//! child process; the clients run in this one on `--client-threads` worker threads. They share
//! the machine, so (b) measures both together and reports the CPU each used. Everything is
//! bounded in count and time.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::{Child, ExitCode, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use futures_util::{SinkExt, StreamExt};
use prost::Message as _;
use signcast_proto::v1::{self, session_command::Command, stream_event::Event};
use tokio::io::{AsyncBufReadExt, AsyncReadExt, AsyncWriteExt, BufReader};
use tokio::net::TcpStream;
use tokio::sync::{Semaphore, watch};
use tokio_tungstenite::tungstenite::{Message, client::IntoClientRequest};

#[derive(Debug, clap::Subcommand)]
pub enum BenchCommand {
    /// Benchmark the service on loopback (starts `signcast serve` unless --http is given).
    Serve(ServeBench),
}

#[derive(Debug, clap::Args)]
pub struct ServeBench {
    /// Use a server already running at this HTTP address instead of starting one.
    #[arg(long)]
    http: Option<SocketAddr>,
    /// Avatar folders for the server this command starts (as `serve --avatars`).
    #[arg(long = "avatars")]
    avatars: Vec<PathBuf>,
    /// Avatar to animate (default: the first one listed).
    #[arg(long)]
    avatar: Option<String>,
    /// A SiGML file to use as the typical sign (default: a built-in one-sign document).
    #[arg(long)]
    sigml: Option<PathBuf>,
    /// Seconds of animate requests for (a).
    #[arg(long, default_value_t = 3.0)]
    animate_seconds: f64,
    /// Concurrent animate clients for (a).
    #[arg(long, default_value_t = 4)]
    animate_clients: usize,
    /// Stream counts tried for (b), in order; stops at the first that misses the target.
    #[arg(long, value_delimiter = ',', default_value = "250,500,1000,1500,2000")]
    streams: Vec<usize>,
    /// Measure every count of --streams, even after one missed the target.
    #[arg(long)]
    keep_going: bool,
    /// Seconds each step of (b) is measured.
    #[arg(long, default_value_t = 5.0)]
    stream_seconds: f64,
    /// Seconds between every stream of a step of (b) playing and its window opening.
    #[arg(long, default_value_t = 1.0)]
    stream_settle: f64,
    /// Worker threads of the bench's own runtime (the clients); the server is a separate
    /// process with its own.
    #[arg(long, default_value_t = 1)]
    client_threads: usize,
    /// p99 lateness target for (b), milliseconds.
    #[arg(long, default_value_t = 20.0)]
    lateness_ms: f64,
    /// Streams started one after another for (c).
    #[arg(long, default_value_t = 200)]
    first_frames: usize,
    /// Idle streams opened for (d).
    #[arg(long, default_value_t = 1000)]
    idle_streams: usize,
}

pub fn run(cmd: BenchCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        BenchCommand::Serve(args) => {
            let rt = tokio::runtime::Builder::new_multi_thread()
                .worker_threads(args.client_threads.max(1))
                .enable_all()
                .build()?;
            rt.block_on(bench(args))?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// A server started by the bench, stopped on drop.
struct Started {
    child: Child,
}

impl Drop for Started {
    fn drop(&mut self) {
        let _ = std::process::Command::new("kill")
            .arg("-TERM")
            .arg(self.child.id().to_string())
            .status();
        let deadline = Instant::now() + Duration::from_secs(15);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_server(avatars: &[PathBuf], max_streams: usize) -> anyhow::Result<(Started, SocketAddr)> {
    use std::io::BufRead;
    let exe = std::env::current_exe()?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["serve", "--http", "127.0.0.1:0", "--grpc", "127.0.0.1:0"])
        .arg("--max-streams")
        .arg(max_streams.to_string());
    for a in avatars {
        cmd.arg("--avatars").arg(a);
    }
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .context("starting signcast serve")?;
    let stdout = child.stdout.take().context("server stdout")?;
    let started = Started { child };
    let mut line = String::new();
    std::io::BufReader::new(stdout).read_line(&mut line)?;
    let http = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("http="))
        .with_context(|| format!("server did not print its address (got {line:?})"))?
        .parse()?;
    Ok((started, http))
}

const TYPICAL_SIGN: &str = "<sigml><hns_sign gloss=\"HOUSE\"><hamnosys_manual><hamflathand/>\
<hamextfingeru/><hampalml/><hamshoulders/><hammoveo/></hamnosys_manual></hns_sign></sigml>";

/// Most copies of the sign document in one stream's clip (the server's default sign limit
/// is 200).
const MAX_REPEATS: usize = 150;

/// `doc` with the signs of its `<sigml>` body repeated `n` times.
fn repeat_signs(doc: &str, n: usize) -> String {
    let body = doc.trim();
    let body = body.strip_prefix("<sigml>").unwrap_or(body);
    let body = body.strip_suffix("</sigml>").unwrap_or(body);
    format!("<sigml>{}</sigml>", body.repeat(n))
}

/// Duration of `sigml` once synthesised, seconds.
async fn clip_seconds(http: SocketAddr, avatar: &str, sigml: &str) -> anyhow::Result<f64> {
    let body = serde_json::json!({"avatar": avatar, "sigml": sigml, "fps": 25}).to_string();
    let (status, clip) =
        http_request(&mut connect(http).await?, "POST", "/v1/animate", &body).await?;
    if status != 200 {
        bail!(
            "animate failed with {status}: {}",
            String::from_utf8_lossy(&clip)
        );
    }
    let clip: serde_json::Value = serde_json::from_slice(&clip)?;
    clip["duration"]
        .as_f64()
        .context("the animate response has no duration")
}

async fn bench(args: ServeBench) -> anyhow::Result<()> {
    let max_target = args
        .streams
        .iter()
        .copied()
        .max()
        .unwrap_or(0)
        .max(args.idle_streams);
    let (started, http) = match args.http {
        Some(a) => (None, a),
        None => {
            let (s, a) = start_server(&args.avatars, max_target + 16)?;
            (Some(s), a)
        }
    };
    let pid = started.as_ref().map(|s| s.child.id());
    let (_, listing) = http_request(&mut connect(http).await?, "GET", "/v1/avatars", "").await?;
    let listing: serde_json::Value = serde_json::from_slice(&listing)?;
    let avatar = match args.avatar.clone() {
        Some(a) => a,
        None => listing["avatars"][0]["name"]
            .as_str()
            .context("the server lists no avatar")?
            .to_string(),
    };
    let sign = match &args.sigml {
        Some(p) => {
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?
        }
        None => TYPICAL_SIGN.to_string(),
    };
    println!("bench serve: server http://{http}, avatar {avatar}");

    // (a)
    let body = serde_json::json!({"avatar": avatar, "sigml": sign, "fps": 25}).to_string();
    let (count, errors, elapsed) =
        animate_load(http, &body, args.animate_clients, args.animate_seconds).await?;
    println!(
        "(a) animate: {:.0} requests/s ({count} ok, {errors} failed, {} clients, {:.1} s, {} bytes of SiGML)",
        count as f64 / elapsed,
        args.animate_clients,
        elapsed,
        sign.len()
    );

    // (c) before (b), so that it is measured unloaded.
    let mut first = Vec::with_capacity(args.first_frames);
    for _ in 0..args.first_frames {
        first.push(first_frame_latency(http, &avatar, &sign).await?);
    }
    first.sort_by(f64::total_cmp);
    println!(
        "(c) first-frame latency (start command to first frame, paced, {} streams one by one): p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        first.len(),
        pct(&first, 0.50) * 1e3,
        pct(&first, 0.99) * 1e3,
        first.last().copied().unwrap_or(0.0) * 1e3
    );

    // (d) before (b), on a server that has not yet grown its pools for a thousand streams.
    match pid {
        Some(pid) => {
            let (per, n) = idle_memory(http, &avatar, pid, args.idle_streams).await?;
            println!(
                "(d) memory per idle stream: {:.1} KiB (server RSS delta over {n} idle sessions)",
                per / 1024.0
            );
        }
        None => {
            println!("(d) memory per idle stream: skipped (needs a server started by the bench)")
        }
    }
    // (b)
    let sign_seconds = clip_seconds(http, &avatar, &sign).await?;
    let mut best = 0;
    for &n in &args.streams {
        // One clip per stream, long enough to outlast start-up, settling and the window.
        let needed = args.stream_settle + args.stream_seconds + 3.0 + 0.012 * n as f64;
        let reps = ((needed / sign_seconds.max(0.04)).ceil() as usize).clamp(1, MAX_REPEATS);
        let long = repeat_signs(&sign, reps);
        let r = paced_streams(
            http,
            pid,
            &avatar,
            &long,
            n,
            args.stream_seconds,
            args.stream_settle,
        )
        .await?;
        let ok = r.passes(n, args.lateness_ms);
        println!(
            "(b) {n} paced streams at 25 fps ({reps} × {sign_seconds:.2} s clip, all playing after {:.1} s, window {:.1} s): \
             lateness p50 {:.2} ms p99 {:.2} ms max {:.1} ms; frames {}/{} received, {} missing, \
             {} skipped by the server, {} lagging events; server queued {} frames, {} of them > 20 ms late; \
             CPU server {} client {:.0}% machine {:.0}% of {} cores; load {}; \
             a bare thread's 40 ms sleeps woke p99 {:.1} ms max {:.1} ms late -> {}",
            r.setup_s,
            args.stream_seconds,
            r.p50_ms,
            r.p99_ms,
            r.max_ms,
            r.received,
            r.expected,
            r.expected.saturating_sub(r.received),
            r.server_skipped,
            r.lagging,
            r.server_queued,
            r.server_late,
            r.server_cpu
                .map_or_else(|| "?".to_string(), |c| format!("{c:.0}%")),
            r.client_cpu,
            r.machine_cpu,
            std::thread::available_parallelism().map_or(1, |c| c.get()),
            r.load,
            r.floor_p99_ms,
            r.floor_max_ms,
            if ok { "ok" } else { "over target" }
        );
        if r.opened != n || r.started != n || r.short > 0 || r.other_clips > 0 {
            println!(
                "(b)   {} of {n} streams opened, {} started, {} clips ended early, {} frames of later clips; first errors: {:?}",
                r.opened,
                r.started,
                r.short,
                r.other_clips,
                r.failed.iter().take(3).collect::<Vec<_>>()
            );
        }
        if ok {
            best = best.max(n);
        } else if !args.keep_going {
            break;
        }
        // Let the server close the last step's streams.
        tokio::time::sleep(Duration::from_millis(1000)).await;
    }
    println!(
        "(b) largest passing: {best} concurrent paced streams (p99 lateness <= {} ms, every frame due in the window received, none skipped)",
        args.lateness_ms
    );

    drop(started);
    Ok(())
}

fn pct(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted.get(i).copied().unwrap_or(0.0)
}

async fn connect(addr: SocketAddr) -> anyhow::Result<BufReader<TcpStream>> {
    let s = TcpStream::connect(addr).await?;
    s.set_nodelay(true)?;
    Ok(BufReader::new(s))
}

/// One HTTP/1.1 request on a keep-alive connection; returns status and body.
async fn http_request(
    conn: &mut BufReader<TcpStream>,
    method: &str,
    path: &str,
    body: &str,
) -> anyhow::Result<(u16, Vec<u8>)> {
    let req = format!(
        "{method} {path} HTTP/1.1\r\nHost: bench\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    conn.get_mut().write_all(req.as_bytes()).await?;
    let mut line = String::new();
    conn.read_line(&mut line).await?;
    let status: u16 = line
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .context("bad status line")?;
    let mut length = 0usize;
    loop {
        line.clear();
        if conn.read_line(&mut line).await? == 0 {
            bail!("connection closed in headers");
        }
        let l = line.trim_end();
        if l.is_empty() {
            break;
        }
        if let Some((k, v)) = l.split_once(':')
            && k.eq_ignore_ascii_case("content-length")
        {
            length = v.trim().parse()?;
        }
    }
    let mut out = vec![0; length];
    conn.read_exact(&mut out).await?;
    Ok((status, out))
}

async fn animate_load(
    http: SocketAddr,
    body: &str,
    clients: usize,
    seconds: f64,
) -> anyhow::Result<(u64, u64, f64)> {
    let started = Instant::now();
    let until = started + Duration::from_secs_f64(seconds);
    let body = Arc::new(body.to_string());
    let mut tasks = Vec::new();
    for _ in 0..clients.max(1) {
        let body = body.clone();
        tasks.push(tokio::spawn(async move {
            let mut conn = connect(http).await?;
            let (mut ok, mut bad) = (0u64, 0u64);
            while Instant::now() < until {
                let (status, _) = http_request(&mut conn, "POST", "/v1/animate", &body).await?;
                if status == 200 { ok += 1 } else { bad += 1 }
            }
            anyhow::Ok((ok, bad))
        }));
    }
    let (mut ok, mut bad) = (0, 0);
    for t in tasks {
        let (o, b) = t.await??;
        ok += o;
        bad += b;
    }
    Ok((ok, bad, started.elapsed().as_secs_f64()))
}

type Ws = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<TcpStream>>;

async fn ws_connect(http: SocketAddr) -> anyhow::Result<Ws> {
    let mut req = format!("ws://{http}/v1/stream").into_client_request()?;
    req.headers_mut()
        .insert("Sec-WebSocket-Protocol", "signcast.v1.proto".parse()?);
    let (ws, _) = tokio_tungstenite::connect_async(req).await?;
    Ok(ws)
}

fn start_cmd(avatar: &str, sigml: &str, close_when_idle: bool) -> Message {
    let cmd = v1::SessionCommand {
        command: Some(Command::Start(v1::SessionStart {
            avatar: avatar.to_string(),
            sigml: sigml.to_string(),
            close_when_idle,
            options: Some(v1::StreamOptions {
                mode: v1::Mode::Paced as i32,
                fps: 25.0,
                ..Default::default()
            }),
        })),
    };
    Message::Binary(cmd.encode_to_vec().into())
}

fn frames_of(msg: &Message) -> Option<Vec<u32>> {
    let Message::Binary(b) = msg else { return None };
    match v1::StreamEvent::decode(b.clone()).ok()?.event? {
        Event::Frames(batch) => Some(batch.frames.iter().map(|f| f.index).collect()),
        _ => None,
    }
}

async fn first_frame_latency(http: SocketAddr, avatar: &str, sigml: &str) -> anyhow::Result<f64> {
    let mut ws = ws_connect(http).await?;
    let t0 = Instant::now();
    ws.send(start_cmd(avatar, sigml, true)).await?;
    while let Some(msg) = ws.next().await {
        if frames_of(&msg?).is_some() {
            let dt = t0.elapsed().as_secs_f64();
            let _ = ws.close(None).await;
            return Ok(dt);
        }
    }
    bail!("stream ended without a frame")
}

/// What one paced stream's client saw: the frames of its clip with their arrival times.
#[derive(Debug, Default)]
struct StreamLog {
    /// Frames per second of wall-clock time (the header's fps × speed).
    rate: f64,
    frame_count: u32,
    /// (frame index, arrival in seconds since the bench's epoch), clip 0 only.
    frames: Vec<(u32, f64)>,
    /// Frames of later clips: there should be none, each stream plays one long clip.
    other_clips: u64,
    lagging: u64,
}

/// One paced client: connect, start, log every frame until `stop`.
async fn paced_client(
    http: SocketAddr,
    start: Message,
    epoch: Instant,
    handshakes: Arc<Semaphore>,
    started: Arc<AtomicUsize>,
    mut stop: watch::Receiver<bool>,
) -> anyhow::Result<StreamLog> {
    let mut ws = {
        // Bounded handshakes, so a thousand connects do not all queue at once.
        let _permit = handshakes.acquire().await?;
        let mut ws = ws_connect(http).await?;
        ws.send(start).await?;
        ws
    };
    let mut log = StreamLog::default();
    let mut first = true;
    // One wait for the stop signal for the whole stream, not one per message.
    let stopped = stop.changed();
    tokio::pin!(stopped);
    loop {
        let msg = tokio::select! {
            biased;
            _ = &mut stopped => break,
            m = ws.next() => match m {
                Some(m) => m?,
                None => break,
            },
        };
        let at = epoch.elapsed().as_secs_f64();
        let Message::Binary(b) = msg else { continue };
        match v1::StreamEvent::decode(b)?.event {
            Some(Event::Header(h)) => log.rate = f64::from(h.fps) * f64::from(h.speed),
            Some(Event::ClipStart(c)) if c.clip == 0 => log.frame_count = c.frame_count,
            Some(Event::Frames(batch)) => {
                for f in batch.frames {
                    if f.clip == 0 {
                        log.frames.push((f.index, at));
                    } else {
                        log.other_clips += 1;
                    }
                }
                if first {
                    first = false;
                    started.fetch_add(1, Ordering::Relaxed);
                }
            }
            Some(Event::Lagging(_)) => log.lagging += 1,
            Some(Event::Error(e)) => bail!("stream error: {} ({})", e.message, e.code),
            _ => {}
        }
    }
    let _ = ws.close(None).await;
    Ok(log)
}

/// Wake-up lateness (seconds) of a bare OS thread sleeping to 40 ms deadlines until `until`:
/// the floor any paced sender on this machine sees at that moment, whatever its code.
fn timer_floor(until: Instant) -> Vec<f64> {
    let period = Duration::from_millis(40);
    let mut late = Vec::new();
    let mut due = Instant::now() + period;
    while due < until {
        if let Some(d) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(d);
        }
        late.push(Instant::now().saturating_duration_since(due).as_secs_f64());
        due += period;
    }
    late
}

/// CPU and server counters at one instant.
struct Sample {
    at: Instant,
    /// utime + stime of the server process, clock ticks.
    server_ticks: Option<u64>,
    /// utime + stime of this (client) process, clock ticks.
    client_ticks: u64,
    /// (busy, total) ticks of the whole machine.
    machine: (u64, u64),
    /// The server's `signcast_frames_skipped_total`.
    skipped: f64,
    /// Paced frames the server queued, and those queued within 20 ms of their due time
    /// (its `signcast_frame_lateness_seconds` histogram).
    queued: f64,
    queued_in_20ms: f64,
}

/// Linux reports process and machine times in USER_HZ ticks, 100 per second.
const TICKS_PER_SECOND: f64 = 100.0;

fn process_ticks(pid: &str) -> anyhow::Result<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat"))?;
    // Fields after the command name (which may contain spaces): state is field 3, utime 14.
    let rest = stat.rsplit_once(')').context("bad /proc/PID/stat")?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: u64 = f.get(11).context("no utime")?.parse()?;
    let stime: u64 = f.get(12).context("no stime")?.parse()?;
    Ok(utime + stime)
}

fn machine_ticks() -> anyhow::Result<(u64, u64)> {
    let stat = std::fs::read_to_string("/proc/stat")?;
    let cpu = stat.lines().next().context("empty /proc/stat")?;
    let v: Vec<u64> = cpu
        .split_whitespace()
        .skip(1)
        .filter_map(|x| x.parse().ok())
        .collect();
    let total: u64 = v.iter().take(8).sum();
    // idle + iowait
    let idle = v.get(3).copied().unwrap_or(0) + v.get(4).copied().unwrap_or(0);
    Ok((total - idle, total))
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

fn metric(text: &str, name: &str) -> f64 {
    text.lines()
        .find_map(|l| l.strip_prefix(name))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(0.0)
}

impl Sample {
    async fn take(http: SocketAddr, pid: Option<u32>) -> anyhow::Result<Self> {
        let at = Instant::now();
        let server_ticks = pid.map(|p| process_ticks(&p.to_string())).transpose()?;
        let client_ticks = process_ticks("self")?;
        let machine = machine_ticks()?;
        let (_, body) = http_request(&mut connect(http).await?, "GET", "/metrics", "").await?;
        let text = String::from_utf8_lossy(&body);
        Ok(Self {
            at,
            server_ticks,
            client_ticks,
            machine,
            skipped: metric(&text, "signcast_frames_skipped_total "),
            queued: metric(&text, "signcast_frame_lateness_seconds_count "),
            queued_in_20ms: metric(
                &text,
                "signcast_frame_lateness_seconds_bucket{le=\"0.02\"} ",
            ),
        })
    }
}

struct PacedResult {
    opened: usize,
    started: usize,
    failed: Vec<String>,
    setup_s: f64,
    /// Frames due within the window, and those of them that arrived.
    expected: u64,
    received: u64,
    lagging: u64,
    /// Streams whose clip ended before the window did (the clip was too short).
    short: usize,
    other_clips: u64,
    p50_ms: f64,
    p99_ms: f64,
    max_ms: f64,
    /// Over the window: frames the server skipped, and frames it queued more than 20 ms late.
    server_skipped: f64,
    server_late: f64,
    server_queued: f64,
    /// CPU over the window, in % of one core.
    server_cpu: Option<f64>,
    client_cpu: f64,
    machine_cpu: f64,
    load: String,
    /// Wake-up lateness of a bare thread sleeping to 40 ms deadlines during the window.
    floor_p99_ms: f64,
    floor_max_ms: f64,
}

impl PacedResult {
    fn passes(&self, n: usize, p99_target_ms: f64) -> bool {
        self.opened == n
            && self.started == n
            && self.expected > 0
            && self.received == self.expected
            && self.lagging == 0
            && self.short == 0
            && self.server_skipped == 0.0
            && self.p99_ms <= p99_target_ms
    }
}

/// `n` concurrent paced streams, each playing one clip longer than the run; frames are
/// measured over a window that opens `settle` after every stream has its first frame.
///
/// Lateness of frame i = its arrival at the client − (S + i / rate), where S is the
/// stream's start on the server's clock (frame 0 is due at S, frame i at S + i × 1/rate). The
/// client cannot read the server's clock, so S is estimated as the earliest value of
/// (arrival_i − i / rate) over all the stream's frames: the server never sends a frame before
/// its due time, so this estimate is at or after S and lateness is under-stated by exactly the
/// smallest lateness any frame of that stream had (its best-case delivery time, well below a
/// millisecond on loopback). Unlike anchoring on frame 0, a late first frame, or a late stretch
/// at the start, cannot hide lateness. The server's own histogram (time from due to queued,
/// on its own clock) is reported next to it.
///
/// Expected frames are those whose due time S + i / rate falls in the window; a frame that
/// does not arrive by the end of the window plus a grace period counts as missing.
async fn paced_streams(
    http: SocketAddr,
    pid: Option<u32>,
    avatar: &str,
    sigml: &str,
    n: usize,
    seconds: f64,
    settle: f64,
) -> anyhow::Result<PacedResult> {
    const HANDSHAKES: usize = 32;
    const GRACE: Duration = Duration::from_millis(300);
    let epoch = Instant::now();
    let handshakes = Arc::new(Semaphore::new(HANDSHAKES));
    let started = Arc::new(AtomicUsize::new(0));
    let failed = Arc::new(AtomicUsize::new(0));
    let (stop_tx, stop_rx) = watch::channel(false);
    let mut tasks = Vec::with_capacity(n);
    for _ in 0..n {
        let start = start_cmd(avatar, sigml, true);
        let (handshakes, started, failed, stop) = (
            handshakes.clone(),
            started.clone(),
            failed.clone(),
            stop_rx.clone(),
        );
        tasks.push(tokio::spawn(async move {
            let r = paced_client(http, start, epoch, handshakes, started, stop).await;
            if r.is_err() {
                failed.fetch_add(1, Ordering::Relaxed);
            }
            r
        }));
    }
    // Every stream playing (or failed), within a generous bound.
    let deadline = Instant::now() + Duration::from_secs(20) + Duration::from_millis(20 * n as u64);
    while started.load(Ordering::Relaxed) + failed.load(Ordering::Relaxed) < n
        && Instant::now() < deadline
    {
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let setup_s = epoch.elapsed().as_secs_f64();
    let window_start = Instant::now() + Duration::from_secs_f64(settle);
    let window_end = window_start + Duration::from_secs_f64(seconds);
    tokio::time::sleep_until(window_start.into()).await;
    let floor = tokio::task::spawn_blocking(move || timer_floor(window_end));
    let before = Sample::take(http, pid).await?;
    tokio::time::sleep_until(window_end.into()).await;
    let after = Sample::take(http, pid).await?;
    tokio::time::sleep(GRACE).await;
    let _ = stop_tx.send(true);
    let mut floor = floor.await?;
    floor.sort_by(f64::total_cmp);

    let mut logs = Vec::with_capacity(n);
    let mut errors = Vec::new();
    for t in tasks {
        match t.await? {
            Ok(log) => logs.push(log),
            Err(e) => errors.push(e.to_string()),
        }
    }
    let (ws, we) = (
        (window_start - epoch).as_secs_f64(),
        (window_end - epoch).as_secs_f64(),
    );
    let mut r = PacedResult {
        opened: n - errors.len(),
        started: started.load(Ordering::Relaxed),
        failed: errors,
        setup_s,
        expected: 0,
        received: 0,
        lagging: 0,
        short: 0,
        other_clips: 0,
        p50_ms: 0.0,
        p99_ms: 0.0,
        max_ms: 0.0,
        server_skipped: after.skipped - before.skipped,
        server_late: (after.queued - before.queued)
            - (after.queued_in_20ms - before.queued_in_20ms),
        server_queued: after.queued - before.queued,
        server_cpu: None,
        client_cpu: 0.0,
        machine_cpu: 0.0,
        load: load_average(),
        floor_p99_ms: pct(&floor, 0.99) * 1e3,
        floor_max_ms: floor.last().copied().unwrap_or(0.0) * 1e3,
    };
    let dt = after.at.duration_since(before.at).as_secs_f64().max(1e-3);
    let percent = |ticks: u64| ticks as f64 / TICKS_PER_SECOND / dt * 100.0;
    r.server_cpu = after
        .server_ticks
        .zip(before.server_ticks)
        .map(|(a, b)| percent(a.saturating_sub(b)));
    r.client_cpu = percent(after.client_ticks.saturating_sub(before.client_ticks));
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get()) as f64;
    let total = after.machine.1.saturating_sub(before.machine.1).max(1) as f64;
    r.machine_cpu = after.machine.0.saturating_sub(before.machine.0) as f64 / total * cores * 100.0;

    let mut lateness = Vec::new();
    for log in &logs {
        r.lagging += log.lagging;
        r.other_clips += log.other_clips;
        if log.rate <= 0.0 || log.frames.is_empty() {
            continue;
        }
        let period = 1.0 / log.rate;
        let due = |i: u32| f64::from(i) * period;
        let s = log
            .frames
            .iter()
            .map(|&(i, at)| at - due(i))
            .fold(f64::INFINITY, f64::min);
        let in_window = |i: u32| (ws..we).contains(&(s + due(i)));
        r.expected += (0..log.frame_count).filter(|&i| in_window(i)).count() as u64;
        if s + due(log.frame_count) < we {
            r.short += 1;
        }
        for &(i, at) in &log.frames {
            if in_window(i) {
                r.received += 1;
                lateness.push(at - (s + due(i)));
            }
        }
    }
    lateness.sort_by(f64::total_cmp);
    r.p50_ms = pct(&lateness, 0.5) * 1e3;
    r.p99_ms = pct(&lateness, 0.99) * 1e3;
    r.max_ms = lateness.last().copied().unwrap_or(0.0) * 1e3;
    Ok(r)
}

fn rss_bytes(pid: u32) -> anyhow::Result<f64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status"))?;
    let kb: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next())
        .context("no VmRSS")?
        .parse()?;
    Ok(kb * 1024.0)
}

/// Server RSS growth per idle session (started, nothing queued, connection open).
async fn idle_memory(
    http: SocketAddr,
    avatar: &str,
    pid: u32,
    n: usize,
) -> anyhow::Result<(f64, usize)> {
    // Warm up allocator pools with a small batch first, so the delta is the streams' own.
    let mut warm = Vec::new();
    for _ in 0..16 {
        let mut ws = ws_connect(http).await?;
        ws.send(start_cmd(avatar, "", false)).await?;
        warm.push(ws);
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let before = rss_bytes(pid)?;
    let mut conns = Vec::with_capacity(n);
    for _ in 0..n {
        let mut ws = ws_connect(http).await?;
        ws.send(start_cmd(avatar, "", false)).await?;
        // Read the header so the session is really up.
        let _ = ws.next().await;
        conns.push(ws);
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    let after = rss_bytes(pid)?;
    let count = conns.len();
    for mut ws in conns.into_iter().chain(warm) {
        let _ = ws.close(None).await;
    }
    Ok(((after - before) / count.max(1) as f64, count))
}
