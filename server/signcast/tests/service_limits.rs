//! Bad input, each with its status, and the server healthy after every one. Needs
//! $SIGNCAST_REFERENCE (reference avatars).
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "service_support.rs"]
mod support;

use futures_util::SinkExt;
use prost::Message as _;
use serde_json::json;
use signcast_proto::v1::{self, signcast_client::SigncastClient};
use support::{Server, assert_healthy, avatar_dir, http, post_json, sigml};
use tokio_tungstenite::tungstenite::Message;

const INVALID_HNS: &str = "<sigml><hns_sign gloss=\"BAD\"><hamnosys_manual><hammoveo/><hamflathand/></hamnosys_manual></hns_sign></sigml>";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_inputs_get_their_status_and_the_server_stays_healthy() {
    let Some(dir) = avatar_dir("bad_inputs", &["anna"]) else {
        return;
    };
    let server = Server::start(
        &dir,
        &[
            "--max-sigml-bytes",
            "20000",
            "--max-signs",
            "5",
            "--max-streams",
            "2",
            "--admin-key",
            "the-admin-key",
        ],
    );
    let animate = |avatar: &str, doc: &str| json!({"avatar": avatar, "sigml": doc, "fps": 25});

    // (name, request body, HTTP status, error code, expect a line number)
    let big = format!("<sigml>{}</sigml>", " ".repeat(30_000));
    let table: Vec<(&str, serde_json::Value, u16, &str, bool)> = vec![
        (
            "malformed XML",
            animate("anna", "<sigml><hns_sign gloss=\"A\"></sigml>"),
            400,
            "invalid_xml",
            true,
        ),
        (
            "invalid HamNoSys",
            animate("anna", INVALID_HNS),
            400,
            "invalid_hamnosys",
            true,
        ),
        (
            "unknown avatar",
            animate("nobody", &sigml(1)),
            404,
            "unknown_avatar",
            false,
        ),
        (
            "oversize SiGML",
            animate("anna", &big),
            413,
            "too_large",
            false,
        ),
        (
            "too many signs",
            animate("anna", &sigml(6)),
            413,
            "too_many_signs",
            false,
        ),
        (
            "bad fps",
            json!({"avatar": "anna", "sigml": sigml(1), "fps": -3}),
            400,
            "invalid_argument",
            false,
        ),
        (
            "not the body schema",
            json!({"avatar": "anna"}),
            400,
            "invalid_json",
            false,
        ),
    ];
    for (name, body, status, code, has_line) in &table {
        let (got, v) = post_json(server.http, "/v1/animate", body);
        assert_eq!(got, *status, "{name}: {v}");
        assert_eq!(v["error"]["code"], *code, "{name}: {v}");
        assert!(
            v["error"]["message"]
                .as_str()
                .is_some_and(|m| !m.is_empty()),
            "{name}: {v}"
        );
        assert_eq!(v["error"]["line"].is_u64(), *has_line, "{name}: {v}");
        assert_healthy(&server);
    }
    let (_, v) = post_json(server.http, "/v1/animate", &table[1].1);
    assert_eq!(
        v["error"]["sign"], 0,
        "invalid HamNoSys names its sign: {v}"
    );

    // A body past the transport limit is cut off with 413 too.
    let huge = vec![b'x'; 200_000];
    let (status, body) = http(
        "POST",
        server.http,
        "/v1/animate",
        &[("Content-Type", "application/json")],
        &huge,
    );
    assert_eq!(status, 413, "{body}");
    assert_healthy(&server);

    // Avatar names cannot walk out of the avatar folder.
    for path in ["/v1/avatars/..%2F..%2Fetc%2Fpasswd", "/v1/avatars/.."] {
        let (status, _) = http("GET", server.http, path, &[], b"");
        assert!(status == 400 || status == 404, "{path}: {status}");
    }
    let (status, _) = http("GET", server.http, "/v1/avatars/anna", &[], b"");
    assert_eq!(status, 200);

    // Admin: no key, wrong key, right key.
    let (status, body) = http("POST", server.http, "/v1/admin/reload", &[], b"");
    assert_eq!(status, 401, "{body}");
    assert!(body.contains("unauthenticated"));
    let (status, _) = http(
        "POST",
        server.http,
        "/v1/admin/reload",
        &[("Authorization", "Bearer wrong-key-x")],
        b"",
    );
    assert_eq!(status, 401);
    let (status, body) = http(
        "POST",
        server.http,
        "/v1/admin/reload",
        &[("Authorization", "Bearer the-admin-key")],
        b"",
    );
    assert_eq!(status, 200, "{body}");
    assert_healthy(&server);

    // gRPC statuses, with the structured error in the details.
    let mut c = SigncastClient::connect(server.grpc_url()).await.unwrap();
    let req = |avatar: &str, doc: &str| v1::AnimateRequest {
        avatar: avatar.into(),
        sigml: doc.into(),
        fps: 25.0,
    };
    let cases = [
        (
            req("anna", "<sigml><oops></sigml>"),
            tonic::Code::InvalidArgument,
            "invalid_xml",
        ),
        (
            req("anna", INVALID_HNS),
            tonic::Code::InvalidArgument,
            "invalid_hamnosys",
        ),
        (
            req("nobody", &sigml(1)),
            tonic::Code::NotFound,
            "unknown_avatar",
        ),
        (
            req("anna", &big),
            tonic::Code::ResourceExhausted,
            "too_large",
        ),
    ];
    for (r, code, detail) in cases {
        let status = c.animate(r).await.unwrap_err();
        assert_eq!(status.code(), code, "{status:?}");
        let e = v1::Error::decode(status.details()).unwrap();
        assert_eq!(e.code, detail);
    }
    // Render (filled by the renderer) shares the avatar lookup.
    let status = c.render(v1::RenderRequest::default()).await.err().unwrap();
    assert_eq!(status.code(), tonic::Code::NotFound);
    assert_healthy(&server);

    // Too many streams: two slots, both taken by long paced streams.
    let long = v1::StreamRequest {
        avatar: "anna".into(),
        sigml: sigml(5),
        options: None,
    };
    let s1 = c.stream(long.clone()).await.unwrap().into_inner();
    let (mut ws, _) = tokio_tungstenite::connect_async(server.ws_url())
        .await
        .unwrap();
    ws.send(Message::Text(
        json!({"start": {"avatar": "anna", "sigml": sigml(5)}})
            .to_string()
            .into(),
    ))
    .await
    .unwrap();
    // Wait until the server holds both.
    let mut waited = 0;
    loop {
        let (_, m) = http("GET", server.http, "/metrics", &[], b"");
        if m.lines().any(|l| l == "signcast_active_streams 2") {
            break;
        }
        waited += 1;
        assert!(waited < 100, "streams did not start");
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    let status = c.stream(long.clone()).await.err().unwrap();
    assert_eq!(status.code(), tonic::Code::ResourceExhausted);
    let refused = tokio_tungstenite::connect_async(server.ws_url())
        .await
        .unwrap_err();
    match refused {
        tokio_tungstenite::tungstenite::Error::Http(resp) => {
            assert_eq!(resp.status().as_u16(), 429)
        }
        other => panic!("expected HTTP 429, got {other}"),
    }
    assert_healthy(&server);
    // Freeing a slot lets the next stream in.
    drop(s1);
    let mut waited = 0;
    loop {
        match c.stream(long.clone()).await {
            Ok(_) => break,
            Err(s) => assert_eq!(s.code(), tonic::Code::ResourceExhausted),
        }
        waited += 1;
        assert!(waited < 100, "slot was not freed");
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    let (_, metrics) = http("GET", server.http, "/metrics", &[], b"");
    assert!(
        metrics.contains(
            "signcast_errors_total{transport=\"http\",route=\"/v1/animate\",code=\"413\"}"
        )
    );
    assert!(metrics.contains(
        "signcast_errors_total{transport=\"grpc\",route=\"Stream\",code=\"ResourceExhausted\"}"
    ));
}
