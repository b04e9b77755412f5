//! The HTTP/JSON mirror of the gRPC service (axum), plus health, readiness, metrics and admin.

use std::sync::Arc;
use std::time::Duration;

use axum::Json;
use axum::Router;
use axum::body::Body;
use axum::extract::rejection::JsonRejection;
use axum::extract::{DefaultBodyLimit, MatchedPath, Path, Query, Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::Deserialize;
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::TraceLayer;

use super::App;
use super::errors::{ApiError, Kind};
use super::registry::validate_name;
use super::session::{find_avatar, synthesize};
use super::streaming::{Phase, check_fps};
use super::websocket;
use super::wire::Plan;

pub fn router(app: App) -> Router {
    // The JSON envelope and escaping can make a body larger than the SiGML it carries.
    let body_limit = app
        .limits
        .max_sigml_bytes
        .saturating_mul(2)
        .saturating_add(64 * 1024);
    Router::new()
        .route("/v1/animate", post(animate))
        .route("/v1/avatars", get(list_avatars))
        .route("/v1/avatars/{name}", get(get_avatar))
        .route("/v1/stream", get(websocket::upgrade))
        .route("/v1/render", post(render))
        .route("/v1/admin/reload", post(reload))
        .route("/healthz", get(|| async { "ok\n" }))
        .route("/readyz", get(ready))
        .route("/metrics", get(metrics))
        .merge(super::viewer::routes())
        .fallback(|| async { ApiError::new(Kind::NotFound, "not_found", "no such route") })
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(middleware::from_fn_with_state(app.clone(), count_requests))
        .layer(TimeoutLayer::with_status_code(
            StatusCode::GATEWAY_TIMEOUT,
            app.limits.request_timeout + Duration::from_secs(1),
        ))
        .layer(TraceLayer::new_for_http())
        .with_state(app)
}

async fn count_requests(State(app): State<App>, req: Request, next: Next) -> Response {
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or_else(|| "unmatched".to_string(), |p| p.as_str().to_string());
    let res = next.run(req).await;
    app.metrics.request("http", &route, res.status().as_str());
    res
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AnimateBody {
    avatar: String,
    sigml: String,
    #[serde(default)]
    fps: Option<f32>,
}

#[derive(Debug, Default, Deserialize)]
struct AnimateQuery {
    #[serde(default)]
    format: Option<String>,
}

fn json_error(rejection: JsonRejection) -> ApiError {
    let kind = match rejection.status() {
        StatusCode::PAYLOAD_TOO_LARGE => Kind::TooLarge,
        _ => Kind::InvalidArgument,
    };
    let code = if kind == Kind::TooLarge {
        "too_large"
    } else {
        "invalid_json"
    };
    ApiError::new(kind, code, rejection.body_text())
}

/// `POST /v1/animate`: the whole clip as JSON (the `signcast.v1.Clip` message), or CAS JSON
/// with `?format=cas`.
async fn animate(
    State(app): State<App>,
    Query(query): Query<AnimateQuery>,
    body: Result<Json<AnimateBody>, JsonRejection>,
) -> Result<Response, ApiError> {
    let Json(body) = body.map_err(json_error)?;
    let fps = check_fps(body.fps.unwrap_or(0.0))?;
    let cas = match query.format.as_deref() {
        None | Some("json") => false,
        Some("cas") => true,
        Some(other) => {
            return Err(ApiError::invalid(format!(
                "unknown format {other:?} (json or cas)"
            )));
        }
    };
    let avatar = find_avatar(&app, &body.avatar)?;
    let clip = synthesize(&app, &avatar, body.sigml, fps).await?;
    let name = avatar.name.clone();
    // Encoding a long clip is real work: keep it off the async threads.
    let bytes = tokio::task::spawn_blocking(move || -> Result<Vec<u8>, ApiError> {
        let mut out = Vec::new();
        if cas {
            signcast_clip::cas::write_vec(&clip.clip, fps, &mut out);
        } else {
            let wire = Plan::new(clip, fps).to_proto(&name);
            serde_json::to_writer(&mut out, &wire)
                .map_err(|e| ApiError::internal(e.to_string()))?;
        }
        Ok(out)
    })
    .await
    .map_err(|e| ApiError::internal(e.to_string()))??;
    Ok(([(header::CONTENT_TYPE, "application/json")], bytes).into_response())
}

async fn list_avatars(State(app): State<App>) -> Response {
    let reg = app.registry.snapshot();
    let avatars: Vec<_> = reg.avatars.values().map(|a| a.summary()).collect();
    Json(serde_json::json!({ "avatars": avatars })).into_response()
}

/// `GET /v1/avatars/{name}` (rig as JSON) and `GET /v1/avatars/{name}.glb` (binary glTF).
async fn get_avatar(
    State(app): State<App>,
    Path(name): Path<String>,
) -> Result<Response, ApiError> {
    let (name, glb) = match name.strip_suffix(".glb") {
        Some(n) => (n.to_string(), true),
        None => (name, false),
    };
    validate_name(&name)
        .map_err(|why| ApiError::new(Kind::InvalidArgument, "invalid_avatar_name", why))?;
    let avatar = find_avatar(&app, &name)?;
    if glb {
        let entry = avatar.clone();
        let bytes = tokio::task::spawn_blocking(move || entry.glb())
            .await
            .map_err(|e| ApiError::internal(e.to_string()))?
            .map_err(|why| ApiError::new(Kind::Unimplemented, "glb_unavailable", why))?;
        return Ok((
            [(header::CONTENT_TYPE, "model/gltf-binary")],
            Body::from(bytes.to_vec()),
        )
            .into_response());
    }
    Ok(Json(serde_json::json!({
        "name": avatar.name,
        "bones": avatar.bones,
        "morphs": avatar.morphs,
    }))
    .into_response())
}

/// `POST /v1/render`: see [`super::render::http`].
async fn render(
    State(app): State<App>,
    body: Result<Json<super::render::RenderBody>, JsonRejection>,
) -> Result<Response, ApiError> {
    let Json(body) = body.map_err(json_error)?;
    super::render::http(&app, body).await
}

async fn ready(State(app): State<App>) -> Response {
    let running = *app.phase.borrow() == Phase::Running;
    let avatars = app.registry.snapshot().avatars.len();
    if running && avatars > 0 {
        (StatusCode::OK, format!("ready: {avatars} avatars\n")).into_response()
    } else if !running {
        (StatusCode::SERVICE_UNAVAILABLE, "shutting down\n").into_response()
    } else {
        (StatusCode::SERVICE_UNAVAILABLE, "no avatars\n").into_response()
    }
}

async fn metrics(State(app): State<App>) -> Response {
    let mut text = app.metrics.render();
    // The pool counts its own places; the gauge is read from it rather than kept twice.
    text.push_str(&format!(
        "# HELP signcast_renders Renders running or waiting for a worker.\n# TYPE signcast_renders gauge\nsigncast_renders {}\n",
        app.renders.admitted()
    ));
    ([(header::CONTENT_TYPE, "text/plain; version=0.0.4")], text).into_response()
}

/// `POST /v1/admin/reload` with `Authorization: Bearer KEY`.
async fn reload(State(app): State<App>, headers: HeaderMap) -> Result<Response, ApiError> {
    let key = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "))
        .map(str::trim);
    let Some(key) = key else {
        return Err(ApiError::new(
            Kind::Unauthenticated,
            "unauthenticated",
            "missing bearer key",
        ));
    };
    if !app.is_admin(key) {
        return Err(ApiError::new(
            Kind::Unauthenticated,
            "unauthenticated",
            "unknown admin key",
        ));
    }
    let worker = Arc::clone(&app);
    match tokio::task::spawn_blocking(move || worker.reload()).await {
        Ok(Ok(n)) => Ok(Json(serde_json::json!({ "avatars": n })).into_response()),
        Ok(Err(e)) => Err(ApiError::new(
            Kind::InvalidArgument,
            "reload_failed",
            format!("reload failed, the previous avatars stay: {e:#}"),
        )),
        Err(e) => Err(ApiError::internal(e.to_string())),
    }
}
