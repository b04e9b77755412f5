//! `GET /v1/stream`: a session over WebSocket. Each message is one session command from the
//! client and one stream event from the server: JSON text (the oneof alone, e.g.
//! `{"enqueue": {"sigml": "…"}}` and `{"frames": {"frames": [...]}}`), or binary protobuf
//! (`SessionCommand` / `StreamEvent`) when the client asks for subprotocol `signcast.v1.proto`.
//! The first command must be `start`.

use axum::extract::State;
use axum::extract::ws::{CloseFrame, Message, Utf8Bytes, WebSocket, WebSocketUpgrade};
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use futures_util::{SinkExt, StreamExt};
use prost::Message as _;
use signcast_proto::v1::{self, session_command::Command, stream_event::Event};

use super::App;
use super::errors::{ApiError, Kind};
use super::session::Session;

/// Subprotocol for binary protobuf messages.
pub const PROTO_SUBPROTOCOL: &str = "signcast.v1.proto";

pub async fn upgrade(State(app): State<App>, headers: HeaderMap, ws: WebSocketUpgrade) -> Response {
    // Refuse before upgrading when no slot is free, so the client gets a plain 429.
    if app.streams.available_permits() == 0 {
        return ApiError::new(
            Kind::Exhausted,
            "too_many_streams",
            format!(
                "all {} stream slots are in use; try again later",
                app.limits.max_streams
            ),
        )
        .into_response();
    }
    let binary = headers
        .get_all("sec-websocket-protocol")
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|p| p.trim() == PROTO_SUBPROTOCOL);
    let ws = if binary {
        ws.protocols([PROTO_SUBPROTOCOL])
    } else {
        ws
    };
    let max = app
        .limits
        .max_sigml_bytes
        .saturating_mul(2)
        .saturating_add(64 * 1024);
    // Small initial buffers: an idle session should cost kilobytes, not tungstenite's default
    // 128 KiB for each direction; they grow for the rare large message.
    ws.max_message_size(max)
        .max_frame_size(max)
        .read_buffer_size(4 * 1024)
        .write_buffer_size(4 * 1024)
        .on_upgrade(move |socket| handle(app, socket, binary))
        .into_response()
}

fn decode(msg: Message, binary: bool) -> Option<Result<v1::SessionCommand, ApiError>> {
    match msg {
        Message::Text(t) => Some(
            serde_json::from_str::<Command>(t.as_str())
                .map(|c| v1::SessionCommand { command: Some(c) })
                .map_err(|e| {
                    ApiError::new(
                        Kind::InvalidArgument,
                        "invalid_command",
                        format!("not a session command: {e}"),
                    )
                }),
        ),
        Message::Binary(b) if binary => Some(v1::SessionCommand::decode(b).map_err(|e| {
            ApiError::new(
                Kind::InvalidArgument,
                "invalid_command",
                format!("not a SessionCommand: {e}"),
            )
        })),
        Message::Binary(_) => Some(Err(ApiError::invalid(format!(
            "binary messages need subprotocol {PROTO_SUBPROTOCOL}"
        )))),
        Message::Ping(_) | Message::Pong(_) => None,
        Message::Close(_) => None,
    }
}

fn encode(ev: &v1::StreamEvent, binary: bool) -> Message {
    if binary {
        Message::Binary(ev.encode_to_vec().into())
    } else {
        match &ev.event {
            Some(e) => Message::Text(serde_json::to_string(e).unwrap_or_default().into()),
            None => Message::Text("{}".into()),
        }
    }
}

fn error_event(e: &ApiError) -> v1::StreamEvent {
    v1::StreamEvent {
        event: Some(Event::Error(e.to_proto())),
    }
}

async fn handle(app: App, socket: WebSocket, binary: bool) {
    let (mut sink, mut stream) = socket.split();
    // The first command, within the request timeout.
    let first = tokio::time::timeout(app.limits.request_timeout, async {
        while let Some(Ok(msg)) = stream.next().await {
            if matches!(msg, Message::Close(_)) {
                return None;
            }
            if let Some(cmd) = decode(msg, binary) {
                return Some(cmd);
            }
        }
        None
    })
    .await;
    let first = match first {
        Ok(Some(Ok(cmd))) => cmd,
        Ok(Some(Err(e))) => return close_with(&mut sink, &e, binary).await,
        Ok(None) => return,
        Err(_) => {
            let e = ApiError::new(
                Kind::Timeout,
                "timeout",
                "no start command within the request timeout",
            );
            return close_with(&mut sink, &e, binary).await;
        }
    };
    let (session, mut events) = match Session::start(&app, first).await {
        Ok(s) => s,
        Err(e) => return close_with(&mut sink, &e, binary).await,
    };
    let writer = async {
        while let Some(ev) = events.recv().await {
            let end = matches!(ev.event, Some(Event::End(_)));
            if sink.send(encode(&ev, binary)).await.is_err() {
                return;
            }
            if end {
                let _ = sink
                    .send(Message::Close(Some(CloseFrame {
                        code: 1000,
                        reason: Utf8Bytes::from_static("end"),
                    })))
                    .await;
                return;
            }
        }
    };
    let reader = async {
        while let Some(Ok(msg)) = stream.next().await {
            if matches!(msg, Message::Close(_)) {
                return;
            }
            let sent = match decode(msg, binary) {
                None => continue,
                Some(Ok(cmd)) => session.command(cmd).await,
                // A malformed message is reported in the stream, in order; the session goes on.
                Some(Err(e)) => session.report(e).await,
            };
            if sent.is_err() {
                return;
            }
        }
    };
    tokio::select! {
        _ = writer => {}
        _ = reader => {}
    }
}

async fn close_with<S>(sink: &mut S, e: &ApiError, binary: bool)
where
    S: futures_util::Sink<Message> + Unpin,
{
    let _ = sink.send(encode(&error_event(e), binary)).await;
    let reason: String = e.code.chars().take(100).collect();
    let _ = sink
        .send(Message::Close(Some(CloseFrame {
            code: 1008,
            reason: reason.into(),
        })))
        .await;
}
