//! Graceful shutdown and avatar reload, on the real binary. Needs $SIGNCAST_REFERENCE.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "service_support.rs"]
mod support;

use std::time::{Duration, Instant};

use signcast_proto::v1::{self, signcast_client::SigncastClient, stream_event::Event};
use support::{Server, avatar_dir, http, link_avatar, sigml};

async fn drain(mut s: tonic::Streaming<v1::StreamEvent>) -> (usize, Option<v1::End>) {
    let mut frames = 0;
    let mut end = None;
    while let Ok(Some(ev)) = s.message().await {
        match ev.event {
            Some(Event::Frames(b)) => frames += b.frames.len(),
            Some(Event::End(e)) => end = Some(e),
            _ => {}
        }
    }
    (frames, end)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_lets_streams_finish_then_exits_zero() {
    let Some(dir) = avatar_dir("sigterm_finish", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &["--shutdown-grace", "10"]);
    let mut c = SigncastClient::connect(server.grpc_url()).await.unwrap();
    let req = v1::StreamRequest {
        avatar: "anna".into(),
        sigml: sigml(2),
        options: None,
    };
    let stream = c.stream(req).await.unwrap().into_inner();
    let expected = {
        let clip = c
            .animate(v1::AnimateRequest {
                avatar: "anna".into(),
                sigml: sigml(2),
                fps: 25.0,
            })
            .await
            .unwrap();
        clip.into_inner().frames.len()
    };
    let reader = tokio::spawn(drain(stream));
    tokio::time::sleep(Duration::from_millis(300)).await;
    let http_addr = server.http;
    let (status, took) =
        tokio::task::spawn_blocking(move || server.terminate(Duration::from_secs(15)))
            .await
            .unwrap();
    let (frames, end) = reader.await.unwrap();
    assert!(status.success(), "exit status {status:?}");
    let end = end.unwrap();
    // Paced frames are only skipped when the (loaded) server wakes late; none go missing.
    assert_eq!(
        frames as u64 + end.frames_skipped,
        expected as u64,
        "the running stream played to its end"
    );
    assert!(frames * 10 >= expected * 9, "{frames} of {expected}");
    assert_eq!(end.reason, v1::end::Reason::Completed as i32);
    assert!(took < Duration::from_secs(8), "exit took {took:?}");
    assert!(
        std::net::TcpStream::connect(http_addr).is_err(),
        "still accepting after exit"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_ends_streams_at_the_deadline() {
    let Some(dir) = avatar_dir("sigterm_deadline", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &["--shutdown-grace", "0.5"]);
    let mut c = SigncastClient::connect(server.grpc_url()).await.unwrap();
    let req = v1::StreamRequest {
        avatar: "anna".into(),
        sigml: sigml(20),
        options: None,
    };
    let reader = tokio::spawn(drain(c.stream(req).await.unwrap().into_inner()));
    tokio::time::sleep(Duration::from_millis(300)).await;
    let http_addr = server.http;
    let started = Instant::now();
    let (status, took) =
        tokio::task::spawn_blocking(move || server.terminate(Duration::from_secs(10)))
            .await
            .unwrap();
    let (frames, end) = reader.await.unwrap();
    assert!(status.success(), "exit status {status:?}");
    assert_eq!(end.unwrap().reason, v1::end::Reason::Shutdown as i32);
    assert!(frames > 0 && frames < 100, "{frames} frames");
    assert!(
        took < Duration::from_secs(4),
        "exit took {took:?} ({:?} since the signal)",
        started.elapsed()
    );
    let _ = http_addr;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn reload_by_admin_call_and_by_sighup() {
    let Some(dir) = avatar_dir("reload", &["anna"]) else {
        return;
    };
    let server = Server::start(&dir, &["--admin-key", "reload-key-1"]);
    let names = |server: &Server| -> Vec<String> {
        let (_, body) = http("GET", server.http, "/v1/avatars", &[], b"");
        let v: serde_json::Value = serde_json::from_str(&body).unwrap();
        v["avatars"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names(&server), ["anna"]);
    link_avatar(&dir, "marc");
    assert_eq!(names(&server), ["anna"], "nothing changes before a reload");
    let (status, body) = http(
        "POST",
        server.http,
        "/v1/admin/reload",
        &[("Authorization", "Bearer reload-key-1")],
        b"",
    );
    assert_eq!(status, 200, "{body}");
    assert_eq!(names(&server), ["anna", "marc"]);

    link_avatar(&dir, "siggi");
    server.signal("HUP");
    let deadline = Instant::now() + Duration::from_secs(20);
    while names(&server).len() < 3 {
        assert!(Instant::now() < deadline, "SIGHUP did not reload");
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(names(&server), ["anna", "marc", "siggi"]);
    // An invalid avatar folder name is skipped, not served.
    std::fs::create_dir_all(dir.join("bad name")).unwrap();
    std::fs::write(dir.join("bad name").join("asd.xml"), "<x/>").unwrap();
    let (status, _) = http(
        "POST",
        server.http,
        "/v1/admin/reload",
        &[("Authorization", "Bearer reload-key-1")],
        b"",
    );
    assert_eq!(status, 200);
    assert_eq!(names(&server), ["anna", "marc", "siggi"]);
}
