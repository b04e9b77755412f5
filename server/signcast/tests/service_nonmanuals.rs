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
