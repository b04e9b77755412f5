//! The service end to end on loopback: the real `signcast serve` binary, a tonic client and a
//! tokio-tungstenite WebSocket client. Needs $SIGNCAST_REFERENCE (reference avatars).
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "service_support.rs"]
mod support;

use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use prost::Message as _;
use signcast_proto::rotation;
use signcast_proto::v1::{self, signcast_client::SigncastClient, stream_event::Event};
use support::{Server, avatar_dir, frame_count, http, post_json, sigml};
use tokio_tungstenite::tungstenite::{Message, client::IntoClientRequest};

async fn client(server: &Server) -> SigncastClient<tonic::transport::Channel> {
    SigncastClient::connect(server.grpc_url()).await.unwrap()
}

fn stream_req(n: usize, mode: v1::Mode, speed: f32) -> v1::StreamRequest {
    v1::StreamRequest {
        avatar: "anna".into(),
        sigml: sigml(n),
        options: Some(v1::StreamOptions {
            mode: mode as i32,
            fps: 25.0,
            speed,
            ..Default::default()
        }),
    }
}

/// All events of a gRPC stream, with their arrival times.
async fn collect(mut s: tonic::Streaming<v1::StreamEvent>) -> Vec<(Instant, Event)> {
    let mut out = Vec::new();
    while let Some(ev) = s.message().await.unwrap() {
        out.push((Instant::now(), ev.event.unwrap()));
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn grpc_rig_and_animate_agree_with_http_cas() {
    let Some(dir) = avatar_dir("grpc_rig_and_animate", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &[]);
    let mut c = client(&server).await;

    let list = c
        .list_avatars(v1::ListAvatarsRequest {})
        .await
        .unwrap()
        .into_inner();
    assert_eq!(
        list.avatars
            .iter()
            .map(|a| a.name.as_str())
            .collect::<Vec<_>>(),
        ["anna"]
    );
    let rig = c
        .get_avatar(v1::GetAvatarRequest {
            name: "anna".into(),
            skip_glb: true,
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(rig.bones.len() as u32, list.avatars[0].bone_count);
    assert_eq!(rig.bones[0].name, "ROOT");
    for (i, b) in rig.bones.iter().enumerate() {
        assert!(
            b.parent < i as i32,
            "bone {i} {} has parent {} (parents come first)",
            b.name,
            b.parent
        );
        assert_eq!((b.rest_translation.len(), b.rest_rotation.len()), (3, 4));
    }

    // The glb over gRPC and over HTTP: the same binary glTF.
    let asset = c
        .get_avatar(v1::GetAvatarRequest {
            name: "anna".into(),
            skip_glb: false,
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(asset.glb.get(..4), Some(&b"glTF"[..]));
    let (status, glb) = http("GET", server.http, "/v1/avatars/anna.glb", &[], b"");
    assert_eq!(status, 200);
    assert!(glb.starts_with("glTF"));

    let doc = sigml(2);
    let clip = c
        .animate(v1::AnimateRequest {
            avatar: "anna".into(),
            sigml: doc.clone(),
            fps: 25.0,
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(clip.frames.len(), frame_count(clip.duration as f64, 25.0));
    assert_eq!(clip.bones.len(), rig.bones.len());
    assert_eq!(clip.signs.len(), 2);
    assert!(clip.frames[0].key && clip.frames[0].rotations.len() == clip.bones.len());
    assert!(
        clip.frames[1..]
            .iter()
            .all(|f| !f.key && f.rotations.len() == clip.moving_bones.len())
    );
    assert!(clip.moving_bones.len() < clip.bones.len());

    // The same clip through an independent path: HTTP CAS JSON (floats, 5 decimals).
    let (status, cas) = post_json(
        server.http,
        "/v1/animate?format=cas",
        &serde_json::json!({"avatar": "anna", "sigml": doc, "fps": 25}),
    );
    assert_eq!(status, 200);
    let cas_frames: Vec<&serde_json::Value> = cas
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| s["frames"].as_array().unwrap())
        .collect();
    assert_eq!(cas_frames.len(), clip.frames.len());
    let mut pose = vec![[0.0f32, 0.0, 0.0, 1.0]; clip.bones.len()];
    let mut worst = 0.0f64;
    for (f, cf) in clip.frames.iter().zip(&cas_frames) {
        let slots: Vec<usize> = if f.key {
            (0..clip.bones.len()).collect()
        } else {
            clip.moving_bones.iter().map(|&i| i as usize).collect()
        };
        for (&slot, &packed) in slots.iter().zip(&f.rotations) {
            pose[slot] = rotation::decode(packed);
        }
        for (i, b) in cf["bones"].as_array().unwrap().iter().enumerate() {
            assert_eq!(b["id4cc"], clip.bones[i].as_str());
            let r: Vec<f32> = b["rot"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap() as f32)
                .collect();
            worst = worst.max(rotation::angle_between(pose[i], [r[0], r[1], r[2], r[3]]));
        }
    }
    // Wire quantization plus CAS's 5-decimal rounding.
    assert!(worst < rotation::MAX_ANGLE_ERROR + 5e-5, "worst {worst}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn grpc_stream_burst_and_paced() {
    let Some(dir) = avatar_dir("grpc_stream", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &[]);
    let mut c = client(&server).await;

    // Burst: everything, in order: header, clip start, marks around frames, end.
    let events = collect(
        c.stream(stream_req(3, v1::Mode::Burst, 1.0))
            .await
            .unwrap()
            .into_inner(),
    )
    .await;
    let Event::Header(h) = &events[0].1 else {
        panic!("first event {:?}", events[0].1)
    };
    assert_eq!(h.rotation_encoding, rotation::ENCODING);
    let Event::ClipStart(cs) = &events[1].1 else {
        panic!("second event {:?}", events[1].1)
    };
    assert_eq!(cs.signs.len(), 3);
    let mut frames = 0usize;
    let mut marks = Vec::new();
    for (_, e) in &events[2..events.len() - 1] {
        match e {
            Event::Frames(b) => {
                for f in &b.frames {
                    assert_eq!(f.index as usize, frames, "frames in order, none missing");
                    let expected = if frames == 0 {
                        h.bones.len()
                    } else {
                        cs.moving_bones.len()
                    };
                    assert_eq!(f.rotations.len(), expected);
                    frames += 1;
                }
            }
            Event::Sign(m) => marks.push((m.kind, m.sign, m.gloss.clone(), frames)),
            other => panic!("unexpected {other:?}"),
        }
    }
    assert_eq!(frames, cs.frame_count as usize);
    let kinds: Vec<(i32, u32)> = marks.iter().map(|m| (m.0, m.1)).collect();
    let (s, e) = (
        v1::sign_mark::Kind::Start as i32,
        v1::sign_mark::Kind::End as i32,
    );
    assert_eq!(kinds, [(s, 0), (e, 0), (s, 1), (e, 1), (s, 2), (e, 2)]);
    assert_eq!(marks[2].2, "sign1");
    let Event::End(end) = &events.last().unwrap().1 else {
        panic!("no end")
    };
    assert_eq!(end.reason, v1::end::Reason::Completed as i32);
    assert_eq!(end.frames_sent as usize, frames);

    // Paced: frames arrive on wall-clock time, at fps × speed.
    for speed in [1.0f32, 2.0] {
        let started = Instant::now();
        let events = collect(
            c.stream(stream_req(2, v1::Mode::Paced, speed))
                .await
                .unwrap()
                .into_inner(),
        )
        .await;
        let times: Vec<(u32, Instant)> = events
            .iter()
            .filter_map(|(t, e)| match e {
                Event::Frames(b) => Some(b.frames.iter().map(move |f| (f.index, *t))),
                _ => None,
            })
            .flatten()
            .collect();
        let (first_index, first_at) = times[0];
        assert_eq!(first_index, 0);
        assert!(first_at - started < Duration::from_millis(500));
        let n = times.len();
        let Some(Event::ClipStart(cs)) = events
            .iter()
            .map(|(_, e)| e)
            .find(|e| matches!(e, Event::ClipStart(_)))
            .cloned()
        else {
            panic!("no clip start")
        };
        // A client that keeps up loses no frame to lag; the server only drops a frame it woke
        // up for too late (a loaded machine), and accounts for it.
        let Some((_, Event::End(end))) = events.last() else {
            panic!("no end")
        };
        assert!(
            !events.iter().any(|(_, e)| matches!(e, Event::Lagging(_))),
            "speed {speed}: lagging"
        );
        assert_eq!(
            n as u64 + end.frames_skipped,
            u64::from(cs.frame_count),
            "speed {speed}"
        );
        assert!(
            n * 10 >= cs.frame_count as usize * 9,
            "speed {speed}: {n} of {} frames",
            cs.frame_count
        );
        // Frame i is due at the stream's start S + i / rate. S is after `started`, so no frame
        // may come before started + i / rate (a burst would); and S is at most the earliest
        // (arrival − i / rate), so lateness measured from that can only be under-stated, never
        // hidden by a late first frame. The bound is loose for a loaded CI machine.
        let rate = 25.0 * f64::from(speed);
        let offset = |i: u32, at: Instant| (at - started).as_secs_f64() - f64::from(i) / rate;
        let s = times
            .iter()
            .map(|&(i, at)| offset(i, at))
            .fold(f64::INFINITY, f64::min);
        assert!(
            s >= 0.0,
            "speed {speed}: a frame came {s:.4} s before its time"
        );
        for &(i, at) in &times {
            let late = offset(i, at) - s;
            assert!(late < 0.25, "speed {speed} frame {i}: {late:.3} s late");
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn grpc_session_commands() {
    let Some(dir) = avatar_dir("grpc_session", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &[]);
    let mut c = client(&server).await;
    let (tx, rx) = tokio::sync::mpsc::channel(8);
    let cmd = |c: v1::session_command::Command| v1::SessionCommand { command: Some(c) };
    use v1::session_command::Command as C;
    tx.send(cmd(C::Start(v1::SessionStart {
        avatar: "anna".into(),
        options: Some(v1::StreamOptions {
            mode: v1::Mode::Paced as i32,
            fps: 25.0,
            ..Default::default()
        }),
        ..Default::default()
    })))
    .await
    .unwrap();
    let mut events = c
        .session(tokio_stream::wrappers::ReceiverStream::new(rx))
        .await
        .unwrap()
        .into_inner();
    assert!(matches!(next(&mut events).await, Event::Header(_)));
    tx.send(cmd(C::Enqueue(v1::Enqueue { sigml: sigml(6) })))
        .await
        .unwrap();
    let mut clip = None;
    let mut last_index = 0;
    let mut open = std::collections::BTreeSet::new();
    let (start_kind, end_kind) = (
        v1::sign_mark::Kind::Start as i32,
        v1::sign_mark::Kind::End as i32,
    );
    // Play a few frames, then pause.
    while last_index < 5 {
        match next(&mut events).await {
            Event::ClipStart(cs) => clip = Some(cs),
            Event::Frames(b) => last_index = b.frames.last().unwrap().index,
            Event::Sign(m) if m.kind == start_kind => {
                open.insert(m.sign);
            }
            Event::Sign(m) => {
                open.remove(&m.sign);
            }
            _ => {}
        }
    }
    let clip = clip.unwrap();
    assert_eq!(clip.signs.len(), 6);
    tx.send(cmd(C::Pause(v1::Pause {}))).await.unwrap();
    let mut state = None;
    while state.is_none() {
        match next(&mut events).await {
            Event::State(s) => state = Some(s),
            Event::Sign(m) if m.kind == start_kind => {
                open.insert(m.sign);
            }
            Event::Sign(m) => {
                open.remove(&m.sign);
            }
            _ => {}
        }
    }
    assert!(state.unwrap().paused);
    // Nothing plays while paused.
    let quiet = tokio::time::timeout(Duration::from_millis(300), events.message()).await;
    assert!(quiet.is_err(), "event while paused: {quiet:?}");
    // Seek into sign 3 and resume: frames go on from there, the open sign ends and sign 3
    // starts.
    let target = clip.signs[3].start + 0.01;
    tx.send(cmd(C::Seek(v1::Seek { time: target })))
        .await
        .unwrap();
    tx.send(cmd(C::Resume(v1::Resume {}))).await.unwrap();
    let mut first_after = None;
    let mut marks = Vec::new();
    while first_after.is_none() {
        match next(&mut events).await {
            Event::Frames(b) => first_after = Some(b.frames[0].index),
            Event::Sign(m) => marks.push((m.kind, m.sign)),
            _ => {}
        }
    }
    assert_eq!(first_after, Some((target * 25.0 - 1e-3).ceil() as u32));
    let mut expected: Vec<(i32, u32)> = open.iter().map(|&s| (end_kind, s)).collect();
    expected.push((start_kind, 3));
    assert_eq!(marks, expected);
    // A bad enqueue is reported in the stream; the session carries on.
    tx.send(cmd(C::Enqueue(v1::Enqueue {
        sigml: "<sigml><oops></sigml>".into(),
    })))
    .await
    .unwrap();
    let mut err = None;
    while err.is_none() {
        if let Event::Error(e) = next(&mut events).await {
            err = Some(e);
        }
    }
    let err = err.unwrap();
    assert_eq!(err.code, "invalid_xml");
    assert_eq!(err.line, 1);
    // Interrupt ends the clip (sign end), then closing our side ends the idle session.
    tx.send(cmd(C::Interrupt(v1::Interrupt {}))).await.unwrap();
    drop(tx);
    let mut saw_end_mark = false;
    loop {
        match next(&mut events).await {
            Event::Sign(m) if m.kind == v1::sign_mark::Kind::End as i32 => saw_end_mark = true,
            Event::End(e) => {
                assert_eq!(e.reason, v1::end::Reason::Completed as i32);
                break;
            }
            _ => {}
        }
    }
    assert!(saw_end_mark);
}

async fn next(events: &mut tonic::Streaming<v1::StreamEvent>) -> Event {
    tokio::time::timeout(Duration::from_secs(5), events.message())
        .await
        .unwrap()
        .unwrap()
        .unwrap()
        .event
        .unwrap()
}

async fn ws_connect(
    server: &Server,
    proto: bool,
) -> tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>> {
    let mut req = server.ws_url().into_client_request().unwrap();
    if proto {
        req.headers_mut().insert(
            "Sec-WebSocket-Protocol",
            "signcast.v1.proto".parse().unwrap(),
        );
    }
    let (ws, resp) = tokio_tungstenite::connect_async(req).await.unwrap();
    let chosen = resp
        .headers()
        .get("sec-websocket-protocol")
        .map(|v| v.to_str().unwrap().to_string());
    assert_eq!(chosen.as_deref(), proto.then_some("signcast.v1.proto"));
    ws
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn websocket_json_and_protobuf() {
    let Some(dir) = avatar_dir("websocket", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &[]);

    // JSON text messages.
    let mut ws = ws_connect(&server, false).await;
    let start = serde_json::json!({"start": {"avatar": "anna", "sigml": sigml(2), "close_when_idle": true,
        "options": {"mode": 1, "fps": 25}}});
    ws.send(Message::Text(start.to_string().into()))
        .await
        .unwrap();
    let mut kinds = Vec::new();
    let mut frames = 0;
    let mut frame_count = 0;
    while let Some(msg) = ws.next().await {
        match msg.unwrap() {
            Message::Text(t) => {
                let v: serde_json::Value = serde_json::from_str(t.as_str()).unwrap();
                let kind = v.as_object().unwrap().keys().next().unwrap().clone();
                if kind == "clip_start" {
                    frame_count = v["clip_start"]["frame_count"].as_u64().unwrap();
                }
                if kind == "frames" {
                    for f in v["frames"]["frames"].as_array().unwrap() {
                        // Packed rotations are exact in a JSON number (< 2^50).
                        for r in f["rotations"].as_array().unwrap() {
                            let r = r.as_u64().unwrap();
                            assert!(r < 1 << 50);
                        }
                        frames += 1;
                    }
                }
                kinds.push(kind);
            }
            Message::Close(_) => break,
            other => panic!("unexpected {other:?}"),
        }
    }
    assert_eq!(kinds.first().map(String::as_str), Some("header"));
    assert_eq!(kinds.get(1).map(String::as_str), Some("clip_start"));
    assert_eq!(kinds.last().map(String::as_str), Some("end"));
    assert_eq!(frames, frame_count);

    // Binary protobuf with the subprotocol; a bad first command gets an error event and a close.
    let mut ws = ws_connect(&server, true).await;
    let start = v1::SessionCommand {
        command: Some(v1::session_command::Command::Start(v1::SessionStart {
            avatar: "nobody".into(),
            ..Default::default()
        })),
    };
    ws.send(Message::Binary(start.encode_to_vec().into()))
        .await
        .unwrap();
    let Message::Binary(b) = ws.next().await.unwrap().unwrap() else {
        panic!("expected binary")
    };
    let Some(Event::Error(e)) = v1::StreamEvent::decode(b).unwrap().event else {
        panic!("expected error")
    };
    assert_eq!(e.code, "unknown_avatar");

    let mut ws = ws_connect(&server, true).await;
    let start = v1::SessionCommand {
        command: Some(v1::session_command::Command::Start(v1::SessionStart {
            avatar: "anna".into(),
            sigml: sigml(1),
            close_when_idle: true,
            options: Some(v1::StreamOptions {
                mode: v1::Mode::Burst as i32,
                ..Default::default()
            }),
        })),
    };
    ws.send(Message::Binary(start.encode_to_vec().into()))
        .await
        .unwrap();
    let mut frames = 0;
    let mut frame_count = 0;
    let mut ended = false;
    while let Some(Ok(Message::Binary(b))) = ws.next().await {
        match v1::StreamEvent::decode(b).unwrap().event.unwrap() {
            Event::ClipStart(cs) => frame_count = cs.frame_count as usize,
            Event::Frames(batch) => frames += batch.frames.len(),
            Event::End(_) => ended = true,
            _ => {}
        }
    }
    assert!(ended);
    assert!(frame_count > 1);
    assert_eq!(frames, frame_count);
}

/// A client that stops reading gets `lagging` (and, with on_lag=end, the end of its stream)
/// while another client's paced stream keeps its time.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn stalled_client_lags_alone() {
    let Some(dir) = avatar_dir("stalled_client", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &["--max-signs", "1000"]);
    // A tiny receive window so the server's socket fills quickly.
    let sock = tokio::net::TcpSocket::new_v4().unwrap();
    sock.set_recv_buffer_size(2048).unwrap();
    let tcp = sock.connect(server.http).await.unwrap();
    let (mut stalled, _) = tokio_tungstenite::client_async(server.ws_url(), tcp)
        .await
        .unwrap();
    let start = serde_json::json!({"start": {"avatar": "anna", "sigml": sigml(600), "close_when_idle": true,
        "options": {"mode": 0, "fps": 240, "speed": 16, "on_lag": 1}}});
    stalled
        .send(Message::Text(start.to_string().into()))
        .await
        .unwrap();

    // Meanwhile a healthy client streams in paced mode and stays on time.
    let mut c = client(&server).await;
    let started = Instant::now();
    let events = collect(
        c.stream(stream_req(2, v1::Mode::Paced, 1.0))
            .await
            .unwrap()
            .into_inner(),
    )
    .await;
    let elapsed = started.elapsed();
    let frames: usize = events
        .iter()
        .map(|(_, e)| {
            if let Event::Frames(b) = e {
                b.frames.len()
            } else {
                0
            }
        })
        .sum();
    let Some((_, Event::End(end))) = events.last() else {
        panic!("no end")
    };
    assert_eq!(end.reason, v1::end::Reason::Completed as i32);
    // Frames are only dropped when the server itself wakes a frame late (a loaded machine).
    let Some(Event::ClipStart(cs)) = events
        .iter()
        .map(|(_, e)| e)
        .find(|e| matches!(e, Event::ClipStart(_)))
        .cloned()
    else {
        panic!("no clip start")
    };
    let total = cs.frame_count as u64;
    assert_eq!(frames as u64 + end.frames_skipped, total);
    assert!(
        frames as u64 >= total * 9 / 10,
        "healthy stream got {frames} of {total} frames"
    );
    assert!(
        elapsed.as_secs_f32() < cs.duration + 1.0,
        "healthy stream took {elapsed:?} for {} s",
        cs.duration
    );

    // Wait until the server has noticed the stall: the kernel's socket buffers (up to 4 MB)
    // fill first, then the stream's queue.
    let deadline = Instant::now() + Duration::from_secs(40);
    loop {
        let (_, metrics) = http("GET", server.http, "/metrics", &[], b"");
        if metrics
            .lines()
            .any(|l| l.starts_with("signcast_lagging_total ") && l != "signcast_lagging_total 0")
        {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the stalled client was never seen lagging"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    // Now read the stalled one: it was told it lagged and its stream ended for it.
    let mut lagging = false;
    let mut reason = None;
    while let Some(Ok(msg)) = stalled.next().await {
        if let Message::Text(t) = msg {
            let v: serde_json::Value = serde_json::from_str(t.as_str()).unwrap();
            lagging |= v.get("lagging").is_some();
            if let Some(e) = v.get("end") {
                reason = e["reason"].as_i64();
            }
        }
    }
    assert!(lagging, "no lagging event");
    assert_eq!(reason, Some(v1::end::Reason::Lagging as i64));
    let (_, metrics) = http("GET", server.http, "/metrics", &[], b"");
    let skipped: f64 = metrics
        .lines()
        .find_map(|l| l.strip_prefix("signcast_frames_skipped_total "))
        .unwrap()
        .parse()
        .unwrap();
    assert!(skipped > 0.0);
}
