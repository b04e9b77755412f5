//! A headless player: connects to a signcast server over gRPC, fetches the avatar (rig + glb),
//! streams a SiGML text in paced mode, plays it through the jitter buffer, skins every shown
//! frame on the CPU, prints the sign events as they play and the achieved frame rate.
//!
//! ```text
//! cargo run -p signcast-client --example headless_player -- --server http://127.0.0.1:50051 \
//!     --avatar anna sign.sigml
//! ```

use std::time::{Duration, Instant};

use anyhow::Context;
use signcast_client::{Client, Decoded, Due, Model, Playback, StreamDecoder};
use signcast_proto::v1;

/// A one-sign HNS-SiGML document used when no file is given.
const DEFAULT_SIGML: &str = r#"<sigml><hns_sign gloss="HELLO"><hamnosys_manual><hamflathand/><hamextfingeru/><hampalmd/><hamshoulders/><hammover/></hamnosys_manual></hns_sign></sigml>"#;

#[tokio::main]
async fn main() -> anyhow::Result<()> {
    let mut server = "http://127.0.0.1:50051".to_string();
    let mut avatar = "anna".to_string();
    let mut file = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--server" => server = args.next().context("--server needs a URL")?,
            "--avatar" => avatar = args.next().context("--avatar needs a name")?,
            other => file = Some(other.to_string()),
        }
    }
    let sigml = match &file {
        Some(f) => std::fs::read_to_string(f).with_context(|| format!("reading {f}"))?,
        None => DEFAULT_SIGML.to_string(),
    };

    let mut client = Client::connect(&server).await?;
    let asset = client
        .avatar(&avatar)
        .await
        .with_context(|| format!("fetching avatar {avatar}"))?;
    let model = Model::from_glb(&asset.glb).context("reading the avatar glb")?;
    println!(
        "avatar {}: {} bones, {} morphs, {} vertices",
        asset.name,
        asset.bones.len(),
        asset.morphs.len(),
        model.vertex_count()
    );

    let options = v1::StreamOptions {
        mode: v1::Mode::Paced as i32,
        fps: 25.0,
        speed: 1.0,
        ..Default::default()
    };
    let mut events = client.stream(&avatar, &sigml, options).await?;
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
    tokio::spawn(async move {
        use futures_util::StreamExt;
        while let Some(ev) = events.next().await {
            if tx.send(ev).is_err() {
                break;
            }
        }
    });

    let mut decoder = StreamDecoder::new();
    let mut playback = Playback::new(0.2, 1.0);
    let mut skinner = model.skinner();
    let mut binding = model.bind(&[], &[]);
    let start = Instant::now();
    let mut first_shown: Option<Instant> = None;
    let (mut shown, mut dropped) = (0usize, 0usize);
    let mut skin_time = Duration::ZERO;
    let mut tick = tokio::time::interval(Duration::from_millis(5));
    let mut open = true;
    while !playback.finished() {
        tick.tick().await;
        while open {
            match rx.try_recv() {
                Ok(ev) => {
                    for d in decoder.apply(ev?)? {
                        match d {
                            Decoded::Header(h) => {
                                binding = model.bind(&h.bones, &h.morphs);
                                println!(
                                    "stream: {} fps, {}/{} bones and {}/{} morphs bound",
                                    h.fps,
                                    binding.bound_bones(),
                                    h.bones.len(),
                                    binding.bound_morphs(),
                                    h.morphs.len()
                                );
                            }
                            Decoded::Frame(f) => playback.push_frame(f),
                            Decoded::Sign(s) => playback.push_sign(s),
                            Decoded::End(e) => {
                                println!(
                                    "stream end: {:?}, {} frames sent",
                                    v1::end::Reason::try_from(e.reason),
                                    e.frames_sent
                                );
                                playback.end_of_stream();
                            }
                            _ => {}
                        }
                    }
                }
                Err(tokio::sync::mpsc::error::TryRecvError::Empty) => break,
                Err(tokio::sync::mpsc::error::TryRecvError::Disconnected) => {
                    open = false;
                    playback.end_of_stream();
                }
            }
        }
        let now = start.elapsed().as_secs_f64();
        for s in playback.due_signs(now) {
            println!(
                "{:7.3} s  sign {} {} {}",
                now,
                s.sign,
                if s.start { "start" } else { "end  " },
                s.gloss
            );
        }
        if let Due::Frame { frame, dropped: d } = playback.poll(now) {
            let t0 = Instant::now();
            skinner.set_pose(&binding, &frame.rotations, &frame.weights);
            let _mesh = skinner.skin();
            skin_time += t0.elapsed();
            first_shown.get_or_insert_with(Instant::now);
            shown += 1;
            dropped += d;
        }
    }
    // Marks at the very end of the clip come due once the last frame has been shown.
    for s in playback.due_signs(f64::INFINITY) {
        println!(
            "{:7.3} s  sign {} {} {}",
            start.elapsed().as_secs_f64(),
            s.sign,
            if s.start { "start" } else { "end  " },
            s.gloss
        );
    }
    let played = first_shown.map_or(0.0, |t| t.elapsed().as_secs_f64());
    let fps = if played > 0.0 {
        shown.saturating_sub(1) as f64 / played
    } else {
        0.0
    };
    println!(
        "played {shown} frames ({dropped} dropped, {} underruns) in {played:.2} s: {fps:.1} fps achieved; skinning {:.3} ms per frame",
        playback.underruns(),
        skin_time.as_secs_f64() * 1e3 / shown.max(1) as f64
    );
    Ok(())
}
