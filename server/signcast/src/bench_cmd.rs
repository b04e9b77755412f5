//! `signcast bench serve`: drives a real server on loopback and prints what it measured.
//!
//! (a) animate requests/s for a typical sign; (b) the largest number of concurrent paced
//! WebSocket streams at 25 fps whose p99 frame lateness stays within 20 ms; (c) first-frame
//! latency of a stream, p50/p99, unloaded; (d) server memory per idle stream. Client and server
//! share the machine, so (b) measures both together. Everything is bounded in count and time.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::{Child, ExitCode, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use futures_util::{SinkExt, StreamExt};
use prost::Message as _;
use signcast_proto::v1::{self, session_command::Command, stream_event::Event};
use tokio::io::{AsyncBufReadExt, AsyncReadExt, AsyncWriteExt, BufReader};
use tokio::net::TcpStream;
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
    /// Seconds each step of (b) is measured.
    #[arg(long, default_value_t = 4.0)]
    stream_seconds: f64,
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

fn many_signs(n: usize) -> String {
    let one = TYPICAL_SIGN
        .trim_start_matches("<sigml>")
        .trim_end_matches("</sigml>");
    format!("<sigml>{}</sigml>", one.repeat(n))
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

    // (b)
    let long = many_signs(((args.stream_seconds + 4.0).ceil() as usize).max(2));
    let mut best = 0;
    for &n in &args.streams {
        let r = paced_streams(http, &avatar, &long, n, args.stream_seconds).await?;
        let ok = r.p99_ms <= args.lateness_ms && r.opened == n && r.skipped == 0;
        println!(
            "(b) {n} paced streams at 25 fps: {} opened, {} frames in {:.1} s ({:.0} frames/s), lateness p50 {:.2} ms p99 {:.2} ms max {:.1} ms, {} skipped -> {}",
            r.opened,
            r.frames,
            args.stream_seconds,
            r.frames as f64 / args.stream_seconds,
            r.p50_ms,
            r.p99_ms,
            r.max_ms,
            r.skipped,
            if ok { "ok" } else { "over target" }
        );
        if !ok {
            break;
        }
        best = n;
        // Let the server close the last step's streams.
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
    println!(
        "(b) largest passing: {best} concurrent paced streams (p99 lateness <= {} ms)",
        args.lateness_ms
    );

    // (d)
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

struct PacedResult {
    opened: usize,
    frames: u64,
    skipped: u64,
    p50_ms: f64,
    p99_ms: f64,
    max_ms: f64,
}

/// `n` paced streams at once; lateness of frame i = arrival − (arrival of frame 0 + i / 25).
async fn paced_streams(
    http: SocketAddr,
    avatar: &str,
    sigml: &str,
    n: usize,
    seconds: f64,
) -> anyhow::Result<PacedResult> {
    let mut conns = Vec::with_capacity(n);
    for _ in 0..n {
        match ws_connect(http).await {
            Ok(ws) => conns.push(ws),
            Err(e) => {
                eprintln!("(b) connection {} failed: {e}", conns.len());
                break;
            }
        }
    }
    let opened = conns.len();
    // Everything starts, then the measured window begins after a short settling time.
    let settle = Duration::from_millis(500);
    let window_start = Instant::now() + settle;
    let window_end = window_start + Duration::from_secs_f64(seconds);
    let mut tasks = Vec::with_capacity(opened);
    for mut ws in conns {
        let start = start_cmd(avatar, sigml, true);
        tasks.push(tokio::spawn(async move {
            let mut lateness = Vec::new();
            let mut skipped = 0u64;
            ws.send(start).await?;
            let mut anchor: Option<(Instant, u32)> = None;
            let mut last: Option<u32> = None;
            loop {
                let msg = match tokio::time::timeout_at(window_end.into(), ws.next()).await {
                    Err(_) | Ok(None) => break,
                    Ok(Some(m)) => m?,
                };
                let now = Instant::now();
                let Some(indices) = frames_of(&msg) else {
                    continue;
                };
                for i in indices {
                    let (t0, i0) = *anchor.get_or_insert((now, i));
                    if let Some(l) = last {
                        skipped += u64::from(i.saturating_sub(l + 1));
                    }
                    last = Some(i);
                    if now >= window_start {
                        let due = t0 + Duration::from_secs_f64(f64::from(i - i0) / 25.0);
                        lateness.push(now.saturating_duration_since(due).as_secs_f64());
                    }
                }
            }
            let _ = ws.close(None).await;
            anyhow::Ok((lateness, skipped))
        }));
    }
    let mut all = Vec::new();
    let mut skipped = 0;
    for t in tasks {
        let (l, s) = t.await??;
        all.extend(l);
        skipped += s;
    }
    all.sort_by(f64::total_cmp);
    Ok(PacedResult {
        opened,
        frames: all.len() as u64,
        skipped,
        p50_ms: pct(&all, 0.5) * 1e3,
        p99_ms: pct(&all, 0.99) * 1e3,
        max_ms: all.last().copied().unwrap_or(0.0) * 1e3,
    })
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
