//! Our Rust client SDK (signcast-client) against the real server on loopback, built-in default
//! avatar: gRPC (list, avatar, stream → decoder → skinning) and the WebSocket session
//! (enqueue, pause, resume, close when idle).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod service_support;

use std::path::Path;
use std::time::Duration;

use futures_util::StreamExt;
use service_support::{Server, frame_count, sigml};
use signcast_client::{Client, Decoded, Model, Rig, StreamDecoder, websocket_session};
use signcast_proto::v1::{self, session_command::Command};

fn built_in() -> Server {
    Server::start(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars"),
        &[],
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn grpc_client_streams_decodes_and_skins_a_clip() {
    let server = built_in();
    let mut client = Client::connect(&server.grpc_url()).await.unwrap();
    let avatars = client.list_avatars().await.unwrap();
    assert!(avatars.iter().any(|a| a.name == "default"), "{avatars:?}");
    let asset = client.avatar("default").await.unwrap();
    let model = Model::from_glb(&asset.glb).unwrap();
    let rig = Rig::from_asset(&asset).unwrap();

    let options = v1::StreamOptions {
        mode: v1::Mode::Burst as i32,
        fps: 25.0,
        ..Default::default()
    };
    let mut events = client.stream("default", &sigml(2), options).await.unwrap();
    let mut decoder = StreamDecoder::new();
    let (mut frames, mut starts, mut duration, mut end) = (Vec::new(), Vec::new(), 0.0, None);
    while let Some(ev) = events.next().await {
        for d in decoder.apply(ev.unwrap()).unwrap() {
            match d {
                Decoded::ClipStart(c) => duration = c.duration,
                Decoded::Frame(f) => frames.push(f),
                Decoded::Sign(s) if s.start => starts.push(s.gloss),
                Decoded::End(e) => end = Some(e),
                _ => {}
            }
        }
    }
    let end = end.expect("an end event");
    assert_eq!(end.reason, v1::end::Reason::Completed as i32);
    assert_eq!(frames.len(), frame_count(f64::from(duration), 25.0));
    assert_eq!(end.frames_sent as usize, frames.len());
    assert_eq!(starts, ["sign0", "sign1"]);

    // Skin the first frame and one mid-sign: the right hand moves; the glb's node hierarchy
    // and the proto rig (two independent descriptions of the skeleton) agree on where the
    // right wrist is.
    let header = decoder.header().unwrap().clone();
    let binding = model.bind(&header.bones, &header.morphs);
    assert_eq!(binding.bound_bones(), header.bones.len());
    let mut skinner = model.skinner();
    let wrist = header.bones.iter().position(|b| b == "RWRI").unwrap();
    let mut at = Vec::new();
    for f in [&frames[0], &frames[frames.len() / 2]] {
        skinner.set_pose(&binding, &f.rotations, &f.weights);
        let mesh = skinner.skin().positions.clone();
        let glb_wrist = skinner.world("RWRI").unwrap().w_axis.truncate();
        let rig_wrist = rig.world(&f.rotations)[wrist].1;
        assert!(
            (glb_wrist - rig_wrist).length() < 1e-3,
            "glb {glb_wrist} vs rig {rig_wrist}"
        );
        at.push((mesh, rig_wrist));
    }
    assert!(
        (at[0].1 - at[1].1).length() > 0.05,
        "the wrist moves: {} -> {}",
        at[0].1,
        at[1].1
    );
    let moved = at[0]
        .0
        .iter()
        .zip(&at[1].0)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0_f32, f32::max);
    assert!(moved > 0.05, "skinned vertices move: {moved} m");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn websocket_session_enqueues_pauses_resumes_and_closes_when_idle() {
    let server = built_in();
    let start = v1::SessionStart {
        avatar: "default".into(),
        options: Some(v1::StreamOptions {
            mode: v1::Mode::Paced as i32,
            fps: 25.0,
            ..Default::default()
        }),
        sigml: sigml(1),
        close_when_idle: true,
    };
    let (sender, mut events) = websocket_session(&server.ws_url(), start).await.unwrap();
    sender
        .send(Command::Enqueue(v1::Enqueue { sigml: sigml(1) }))
        .unwrap();
    let mut decoder = StreamDecoder::new();
    let (mut clips, mut frames) = (0, 0usize);
    // Set when the paused state arrives: until then + 300 ms nothing may be sent, then resume.
    let mut paused_until: Option<tokio::time::Instant> = None;
    let mut resumed = false;
    let mut end = None;
    let deadline = tokio::time::Instant::now() + Duration::from_secs(30);
    while end.is_none() {
        let holding = paused_until.filter(|_| !resumed);
        let ev = match tokio::time::timeout_at(holding.unwrap_or(deadline), events.next()).await {
            Err(_) if holding.is_some() => {
                resumed = true;
                sender.send(Command::Resume(v1::Resume {})).unwrap();
                continue;
            }
            Err(_) => panic!("the session did not end within 30 s"),
            Ok(None) => panic!("the socket closed before an end event"),
            Ok(Some(ev)) => ev.unwrap(),
        };
        for d in decoder.apply(ev).unwrap() {
            match d {
                Decoded::ClipStart(_) => clips += 1,
                Decoded::Frame(_) => {
                    assert!(holding.is_none(), "a frame arrived while paused");
                    frames += 1;
                    if frames == 5 {
                        sender.send(Command::Pause(v1::Pause {})).unwrap();
                    }
                }
                Decoded::State(st) if st.paused && paused_until.is_none() => {
                    paused_until = Some(tokio::time::Instant::now() + Duration::from_millis(300));
                }
                Decoded::End(e) => end = Some(e),
                _ => {}
            }
        }
    }
    let end = end.unwrap();
    assert_eq!(end.reason, v1::end::Reason::Completed as i32, "{end:?}");
    assert!(
        resumed,
        "the pause was acknowledged with a paused state, then resumed"
    );
    assert_eq!(clips, 2, "the start SiGML and the enqueued one both play");
    assert_eq!(end.frames_sent as usize, frames);
}
