//! The service animates nonmanuals, not only the hands: a sign with raised eyebrows and a head
//! nod sent to the real server (built-in default avatar, loopback) comes back with moving
//! morph channels and a moving head; the same sign without them has neither.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod service_support;

use std::path::Path;

use service_support::{Server, post_json};

fn sign(nonmanual: &str) -> String {
    format!(
        "<sigml><hns_sign gloss=\"nm\"><hamnosys_nonmanual>{nonmanual}</hamnosys_nonmanual>\
         <hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/><hamshoulders/><hammoveo/>\
         </hamnosys_manual></hns_sign></sigml>"
    )
}

/// The JSON clip's largest morph weight, and the names of its moving bones.
fn animate(server: &Server, sigml: &str) -> (f64, Vec<String>) {
    let (status, clip) = post_json(
        server.http,
        "/v1/animate",
        &serde_json::json!({"avatar": "default", "sigml": sigml, "fps": 25}),
    );
    assert_eq!(status, 200, "{clip}");
    let bones: Vec<&str> = clip["bones"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_str().unwrap())
        .collect();
    let moving: Vec<String> = clip["moving_bones"]
        .as_array()
        .map(|m| {
            m.iter()
                .map(|i| bones[i.as_u64().unwrap() as usize].to_string())
                .collect()
        })
        .unwrap_or_default();
    let peak = clip["frames"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| f["morph_weights"].as_array().cloned().unwrap_or_default())
        .map(|w| w.as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    (peak, moving)
}

#[test]
fn nonmanuals_reach_the_clip_the_service_sends() {
    let avatars = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars");
    let server = Server::start(&avatars, &[]);

    let (plain_peak, plain_moving) = animate(&server, &sign(""));
    assert!(plain_peak < 1e-6, "no nonmanual, no morph: {plain_peak}");
    assert!(
        !plain_moving.iter().any(|b| b == "HEAD"),
        "{plain_moving:?}"
    );

    let (peak, moving) = animate(
        &server,
        &sign("<hnm_eyebrows tag=\"RB\"/><hnm_head tag=\"NO\"/>"),
    );
    assert!(peak > 0.3, "raised eyebrows move a morph: peak {peak}");
    assert!(
        moving.iter().any(|b| b == "HEAD" || b == "NEC1"),
        "a nod moves the head or neck: {moving:?}"
    );
}

/// A mouth gesture the avatar has no morphs for is performed in part: the client is told so,
/// with the clip (HTTP JSON) and with the clip's start event (WebSocket), and the hands still
/// sign. A fully performed sign carries no warning.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_nonmanual_performed_in_part_is_told_to_the_client() {
    use futures_util::{SinkExt, StreamExt};
    use tokio_tungstenite::tungstenite::Message;

    let avatars = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../avatars");
    let server = Server::start(&avatars, &[]);
    let partial = sign("<hnm_mouthgesture tag=\"D01\"/>");

    let http = server.http;
    let body = |sigml: &str| serde_json::json!({"avatar": "default", "sigml": sigml, "fps": 25});
    let (full_body, partial_body) = (body(&sign("")), body(&partial));
    let (plain, told) = tokio::task::spawn_blocking(move || {
        (
            post_json(http, "/v1/animate", &full_body),
            post_json(http, "/v1/animate", &partial_body),
        )
    })
    .await
    .unwrap();
    assert_eq!(plain.0, 200, "{}", plain.1);
    assert!(
        plain.1["warnings"].as_array().is_none_or(|w| w.is_empty()),
        "{}",
        plain.1["warnings"]
    );
    assert_eq!(told.0, 200, "{}", told.1);
    let warnings = told.1["warnings"].as_array().cloned().unwrap_or_default();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().is_some_and(|w| w.contains("D01"))),
        "HTTP: {warnings:?}"
    );
    assert!(
        !told.1["moving_bones"].as_array().unwrap().is_empty(),
        "the hands still sign"
    );

    let (mut ws, _) = tokio_tungstenite::connect_async(server.ws_url())
        .await
        .unwrap();
    let start = serde_json::json!({"start": {"avatar": "default", "sigml": partial,
        "close_when_idle": true, "options": {"mode": 1, "fps": 25}}});
    ws.send(Message::Text(start.to_string().into()))
        .await
        .unwrap();
    let mut clip_start = None;
    while let Some(msg) = ws.next().await {
        match msg.unwrap() {
            Message::Text(t) => {
                let v: serde_json::Value = serde_json::from_str(t.as_str()).unwrap();
                if let Some(c) = v.get("clip_start") {
                    clip_start = Some(c.clone());
                }
            }
            Message::Close(_) => break,
            _ => {}
        }
    }
    let clip_start = clip_start.expect("a clip_start event");
    let warnings = clip_start["warnings"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().is_some_and(|w| w.contains("D01"))),
        "WebSocket: {clip_start}"
    );
}
