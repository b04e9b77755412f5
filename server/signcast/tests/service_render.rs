//! `POST /v1/render` and the `Render` RPC against the real server with the built-in default
//! avatar: valid MP4 (and tar / PNG frames) with the clip's frame count, and a full render
//! queue refused while streams on the same server keep flowing. Skipped (with a message)
//! when the machine has no Vulkan driver.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "service_support.rs"]
mod support;

use std::io::{Read, Write};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use serde_json::json;
use signcast_proto::v1::{self, signcast_client::SigncastClient, stream_event::Event};
use support::{Server, post_json, sigml};

fn avatars() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars")
}

/// POST `json` and return (status, content type, body bytes): the body is binary.
fn post_bytes(addr: SocketAddr, path: &str, json: &serde_json::Value) -> (u16, String, Vec<u8>) {
    let body = json.to_string();
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    write!(
        s,
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    let split = out.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&out[..split]).to_ascii_lowercase();
    let status = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(
        !head.contains("transfer-encoding: chunked"),
        "expected a sized body: {head}"
    );
    let mime = head
        .lines()
        .find_map(|l| l.strip_prefix("content-type:"))
        .unwrap_or("")
        .trim()
        .to_string();
    (status, mime, out[split + 4..].to_vec())
}

/// True when the server's /metrics has exactly this line.
fn metric_line(addr: SocketAddr, line: &str) -> bool {
    let (status, text) = support::http("GET", addr, "/metrics", &[], b"");
    assert_eq!(status, 200);
    text.lines().any(|l| l == line)
}

fn render_body(signs: usize, format: &str, width: u32, height: u32) -> serde_json::Value {
    json!({"avatar": "default", "sigml": sigml(signs), "fps": 25, "width": width,
           "height": height, "camera": "upper-body", "format": format})
}

/// True (after a message) when the server says there is no Vulkan driver.
fn no_gpu(status: u16, body: &[u8]) -> bool {
    if status != 503 {
        return false;
    }
    let v: serde_json::Value = serde_json::from_slice(body).unwrap();
    assert_eq!(v["error"]["code"], "no_gpu", "{v}");
    let message = v["error"]["message"].as_str().unwrap();
    assert!(message.contains("mesa-vulkan-drivers"), "{message}");
    println!("no Vulkan adapter: skipping the GPU part ({message})");
    true
}

/// Frames of the clip the server synthesises for `doc` at 25 fps (the wire contract's count).
fn clip_frames(addr: SocketAddr, doc: &str) -> usize {
    let (status, v) = post_json(
        addr,
        "/v1/animate",
        &json!({"avatar": "default", "sigml": doc, "fps": 25}),
    );
    assert_eq!(status, 200, "{v}");
    v["frames"].as_array().unwrap().len()
}

fn assert_mp4(bytes: &[u8]) {
    assert!(bytes.len() > 1000, "{} bytes", bytes.len());
    assert_eq!(&bytes[4..8], b"ftyp", "an MP4 starts with its ftyp box");
}

/// (codec, decoded frame count) from ffprobe, or None when ffprobe is not installed.
fn ffprobe(bytes: &[u8], name: &str) -> Option<(String, usize)> {
    let path = std::env::temp_dir().join(format!("signcast-{name}-{}.mp4", std::process::id()));
    std::fs::write(&path, bytes).unwrap();
    let out = std::process::Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=codec_name,nb_read_frames",
            "-of",
            "csv=p=0",
        ])
        .arg(&path)
        .output();
    let _ = std::fs::remove_file(&path);
    let Ok(out) = out else {
        println!("ffprobe not installed: not counting frames");
        return None;
    };
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    let (codec, frames) = text.trim().split_once(',').unwrap();
    Some((codec.to_string(), frames.parse().unwrap()))
}

/// Names in a ustar archive (512-byte headers, octal sizes, data padded to 512).
fn tar_names(mut bytes: &[u8]) -> Vec<String> {
    let mut names = Vec::new();
    while bytes.len() >= 512 && bytes[0] != 0 {
        let name = String::from_utf8_lossy(&bytes[..100])
            .trim_end_matches('\0')
            .to_string();
        let size_field = String::from_utf8_lossy(&bytes[124..136]).into_owned();
        let size = usize::from_str_radix(size_field.trim_matches(['\0', ' ']), 8).unwrap();
        assert_eq!(&bytes[512..520], b"\x89PNG\r\n\x1a\n", "{name} is a PNG");
        names.push(name);
        bytes = &bytes[512 + size.div_ceil(512) * 512..];
    }
    names
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn http_and_grpc_renders_hold_every_frame_of_the_clip() {
    let server = Server::start(&avatars(), &[]);
    let doc = sigml(1);
    let frames = clip_frames(server.http, &doc);
    let addr = server.http;

    let (status, mime, mp4) = tokio::task::spawn_blocking(move || {
        post_bytes(addr, "/v1/render", &render_body(1, "mp4", 320, 180))
    })
    .await
    .unwrap();
    if no_gpu(status, &mp4) {
        return;
    }
    assert_eq!((status, mime.as_str()), (200, "video/mp4"));
    assert_mp4(&mp4);
    if let Some((codec, n)) = ffprobe(&mp4, "http") {
        assert_eq!((codec.as_str(), n), ("h264", frames));
    }

    let (status, mime, tar) = tokio::task::spawn_blocking(move || {
        post_bytes(addr, "/v1/render", &render_body(1, "tar", 160, 90))
    })
    .await
    .unwrap();
    assert_eq!((status, mime.as_str()), (200, "application/x-tar"));
    let names = tar_names(&tar);
    assert_eq!(names.len(), frames);
    assert_eq!(names[0], "frame_00000.png");

    let mut client = SigncastClient::connect(server.grpc_url()).await.unwrap();
    let request = |format: v1::RenderFormat| v1::RenderRequest {
        avatar: "default".into(),
        sigml: doc.clone(),
        fps: 25.0,
        width: 320,
        height: 180,
        format: format as i32,
        camera: String::new(),
    };
    let mut stream = client
        .render(request(v1::RenderFormat::Mp4))
        .await
        .unwrap()
        .into_inner();
    let mut file = Vec::new();
    let mut lasts = Vec::new();
    while let Some(chunk) = stream.message().await.unwrap() {
        file.extend_from_slice(&chunk.data);
        lasts.push(chunk.last);
    }
    assert_eq!(lasts.iter().filter(|l| **l).count(), 1);
    assert_eq!(lasts.last(), Some(&true), "only the final chunk is last");
    assert_mp4(&file);
    if let Some((codec, n)) = ffprobe(&file, "grpc") {
        assert_eq!((codec.as_str(), n), ("h264", frames));
    }

    let mut stream = client
        .render(request(v1::RenderFormat::Png))
        .await
        .unwrap()
        .into_inner();
    let mut numbers = Vec::new();
    while let Some(chunk) = stream.message().await.unwrap() {
        assert_eq!(&chunk.data[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(chunk.last, chunk.frame as usize + 1 == frames);
        numbers.push(chunk.frame as usize);
    }
    assert_eq!(numbers, (0..frames).collect::<Vec<_>>());

    // Bad settings are the caller's fault, with a reason.
    let (status, v) = post_json(
        server.http,
        "/v1/render",
        &json!({"avatar": "default", "sigml": doc, "width": 321, "height": 180}),
    );
    assert_eq!(status, 400, "{v}");
    assert!(
        v["error"]["message"].as_str().unwrap().contains("even"),
        "{v}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_full_render_queue_is_refused_while_streams_keep_flowing() {
    let server = Server::start(
        &avatars(),
        &["--render-workers", "1", "--render-queue", "0"],
    );
    let addr = server.http;
    // A long render takes the only worker.
    let done = Arc::new(AtomicBool::new(false));
    let finished = done.clone();
    let long = std::thread::spawn(move || {
        let r = post_bytes(addr, "/v1/render", &render_body(12, "mp4", 640, 360));
        finished.store(true, Ordering::SeqCst);
        r
    });
    // Wait until the server has taken it (a fixed sleep lost this race on a loaded machine).
    let mut waited = 0;
    while !metric_line(addr, "signcast_renders 1") {
        assert!(waited < 600, "the long render was never admitted");
        waited += 1;
        tokio::time::sleep(Duration::from_millis(50)).await;
    }

    let (status, v) = post_json(addr, "/v1/render", &render_body(1, "mp4", 320, 180));
    if status == 503 {
        assert!(no_gpu(status, v.to_string().as_bytes()));
        return;
    }
    assert!(
        !done.load(Ordering::SeqCst),
        "the long render ended too soon"
    );
    assert_eq!(status, 429, "{v}");
    assert_eq!(v["error"]["code"], "render_queue_full");

    let mut client = SigncastClient::connect(server.grpc_url()).await.unwrap();
    let refused = client
        .render(v1::RenderRequest {
            avatar: "default".into(),
            sigml: sigml(1),
            ..Default::default()
        })
        .await
        .unwrap_err();
    assert_eq!(refused.code(), tonic::Code::ResourceExhausted);

    // A paced stream on the same server plays out in full while the render runs.
    let mut events = client
        .stream(v1::StreamRequest {
            avatar: "default".into(),
            sigml: sigml(1),
            options: Some(v1::StreamOptions {
                mode: v1::Mode::Paced as i32,
                fps: 25.0,
                ..Default::default()
            }),
        })
        .await
        .unwrap()
        .into_inner();
    let (mut expected, mut frames, mut ended) = (None, 0usize, false);
    while let Some(ev) = events.message().await.unwrap() {
        match ev.event.unwrap() {
            Event::ClipStart(cs) => expected = Some(cs.frame_count as usize),
            Event::Frames(b) => frames += b.frames.len(),
            Event::End(end) => {
                // A paced stream on a loaded machine may skip late frames (by design, and
                // counted); every frame is either sent or reported skipped.
                frames += end.frames_skipped as usize;
                ended = true;
            }
            _ => {}
        }
    }
    assert!(ended);
    assert_eq!(Some(frames), expected);
    assert!(
        !done.load(Ordering::SeqCst),
        "the stream must finish while the render is still running"
    );

    let (status, _, mp4) = tokio::task::spawn_blocking(move || long.join().unwrap())
        .await
        .unwrap();
    assert_eq!(status, 200);
    assert_mp4(&mp4);
    // The worker is free again, and already free when the answer arrives.
    assert!(metric_line(addr, "signcast_renders 0"));
    let (status, _, mp4) = tokio::task::spawn_blocking(move || {
        post_bytes(addr, "/v1/render", &render_body(1, "mp4", 160, 90))
    })
    .await
    .unwrap();
    assert_eq!(status, 200);
    assert_mp4(&mp4);
}
