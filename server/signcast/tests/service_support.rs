//! Shared by the service_* tests: start the real `signcast serve` binary on loopback port 0,
//! read the addresses it prints, stop it with a signal.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// A folder of avatar folders for the tests: symlinks to reference avatars (never copies),
/// or None (with a message) when $SIGNCAST_REFERENCE is not set.
pub fn avatar_dir(test: &str, names: &[&str]) -> Option<PathBuf> {
    let Some(reference) = std::env::var_os("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping {test}");
        return None;
    };
    let avatars = Path::new(&reference).join("avatars");
    let dir = std::env::temp_dir().join(format!("signcast-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for name in names.iter().chain(&["COMMON"]) {
        std::os::unix::fs::symlink(avatars.join(name), dir.join(name)).unwrap();
    }
    Some(dir)
}

pub fn link_avatar(dir: &Path, name: &str) {
    let reference = std::env::var_os("SIGNCAST_REFERENCE").unwrap();
    std::os::unix::fs::symlink(
        Path::new(&reference).join("avatars").join(name),
        dir.join(name),
    )
    .unwrap();
}

#[derive(Debug)]
pub struct Server {
    child: Child,
    pub http: SocketAddr,
    pub grpc: SocketAddr,
}

impl Server {
    pub fn start(avatars: &Path, extra: &[&str]) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_signcast"))
            .args([
                "serve",
                "--http",
                "127.0.0.1:0",
                "--grpc",
                "127.0.0.1:0",
                "--avatars",
            ])
            .arg(avatars)
            .args(extra)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start signcast serve");
        let stdout = child.stdout.take().unwrap();
        let mut line = String::new();
        BufReader::new(stdout).read_line(&mut line).unwrap();
        let field = |key: &str| -> SocketAddr {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(key))
                .unwrap_or_else(|| panic!("no {key} in {line:?}"))
                .parse()
                .unwrap()
        };
        let (http, grpc) = (field("http="), field("grpc="));
        Server { child, http, grpc }
    }

    pub fn url(&self, path: &str) -> String {
        format!("http://{}{path}", self.http)
    }

    pub fn ws_url(&self) -> String {
        format!("ws://{}/v1/stream", self.http)
    }

    pub fn grpc_url(&self) -> String {
        format!("http://{}", self.grpc)
    }

    pub fn signal(&self, sig: &str) {
        let ok = Command::new("kill")
            .arg(format!("-{sig}"))
            .arg(self.child.id().to_string())
            .status()
            .unwrap();
        assert!(ok.success());
    }

    /// SIGTERM, then wait (at most `limit`) for the exit status.
    pub fn terminate(mut self, limit: Duration) -> (ExitStatus, Duration) {
        let started = Instant::now();
        self.signal("TERM");
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return (status, started.elapsed());
            }
            assert!(
                started.elapsed() < limit,
                "server did not exit within {limit:?}"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A SiGML document of `n` HNS signs (glosses sign0, sign1, …) in the `hamnosys_manual` form.
pub fn sigml(n: usize) -> String {
    let mut s = String::from("<sigml>\n");
    for i in 0..n {
        s.push_str(&format!(
            "<hns_sign gloss=\"sign{i}\"><hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/><hamshoulders/><hammoveo/></hamnosys_manual></hns_sign>\n"
        ));
    }
    s.push_str("</sigml>\n");
    s
}

/// Minimal HTTP/1.1 client (one request per connection), so the tests need no HTTP crate.
pub fn http(
    method: &str,
    addr: SocketAddr,
    path: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> (u16, String) {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let mut req = format!(
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\nContent-Length: {}\r\n",
        body.len()
    );
    for (k, v) in headers {
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    req.push_str("\r\n");
    s.write_all(req.as_bytes()).unwrap();
    // A server may answer (e.g. 413) before reading the whole body; ignore a reset here.
    let _ = s.write_all(body);
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    let text = String::from_utf8_lossy(&out).into_owned();
    let status = text
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = text
        .split_once("\r\n\r\n")
        .map(|(_, b)| b.to_string())
        .unwrap_or_default();
    // Chunked bodies: good enough to search and parse JSON when there is a single chunk.
    let body = if text
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        body.split_once("\r\n")
            .map(|(_, rest)| rest.rsplitn(3, "\r\n").last().unwrap_or("").to_string())
            .unwrap_or_default()
    } else {
        body
    };
    (status, body)
}

pub fn post_json(
    addr: SocketAddr,
    path: &str,
    json: &serde_json::Value,
) -> (u16, serde_json::Value) {
    let (status, body) = http(
        "POST",
        addr,
        path,
        &[("Content-Type", "application/json")],
        json.to_string().as_bytes(),
    );
    (
        status,
        serde_json::from_str(&body).unwrap_or(serde_json::Value::Null),
    )
}

pub fn assert_healthy(server: &Server) {
    let (status, body) = http("GET", server.http, "/healthz", &[], b"");
    assert_eq!((status, body.trim()), (200, "ok"));
    let (status, v) = post_json(
        server.http,
        "/v1/animate",
        &serde_json::json!({"avatar": "anna", "sigml": sigml(1), "fps": 25}),
    );
    assert_eq!(status, 200, "{v}");
    let duration = v["duration"].as_f64().unwrap();
    assert_eq!(
        v["frames"].as_array().map(Vec::len),
        Some(frame_count(duration, 25.0))
    );
}

/// Frames of a clip of `duration` seconds at `fps` (frame i at i / fps, the last one before the
/// end, at least one), as the wire contract defines them.
pub fn frame_count(duration: f64, fps: f64) -> usize {
    ((duration * fps - 1e-3).ceil() as usize).max(1)
}
