//! The browser viewer (client-sdk/web), built into the binary so a server started anywhere
//! serves it at `/` with no build step and no files beside it.

use axum::Router;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

/// (path, content type, bytes) of every file the page loads.
const FILES: &[(&str, &str, &[u8])] = &[
    (
        "/",
        "text/html; charset=utf-8",
        include_bytes!("../../../../client-sdk/web/index.html"),
    ),
    (
        "/viewer.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../../../client-sdk/web/viewer.js"),
    ),
    (
        "/vendor/three/build/three.module.min.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../../../client-sdk/web/vendor/three/build/three.module.min.js"),
    ),
    (
        "/vendor/three/examples/jsm/loaders/GLTFLoader.js",
        "text/javascript; charset=utf-8",
        include_bytes!(
            "../../../../client-sdk/web/vendor/three/examples/jsm/loaders/GLTFLoader.js"
        ),
    ),
    (
        "/vendor/three/examples/jsm/utils/BufferGeometryUtils.js",
        "text/javascript; charset=utf-8",
        include_bytes!(
            "../../../../client-sdk/web/vendor/three/examples/jsm/utils/BufferGeometryUtils.js"
        ),
    ),
    (
        "/vendor/three/LICENSE",
        "text/plain; charset=utf-8",
        include_bytes!("../../../../client-sdk/web/vendor/three/LICENSE"),
    ),
];

/// Routes for the viewer's files, to merge into the service's router.
pub fn routes<S: Clone + Send + Sync + 'static>() -> Router<S> {
    let mut router = Router::new();
    for &(path, mime, bytes) in FILES {
        router = router.route(path, get(move || async move { file(mime, bytes) }));
    }
    router.route(
        "/index.html",
        get(|| async { file(FILES[0].1, FILES[0].2) }),
    )
}

fn file(mime: &'static str, bytes: &'static [u8]) -> Response {
    (
        StatusCode::OK,
        [
            (header::CONTENT_TYPE, mime),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        bytes,
    )
        .into_response()
}
