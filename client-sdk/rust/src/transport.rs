//! Connecting to a signcast server: gRPC (tonic) or the WebSocket session endpoint
//! `GET /v1/stream` with binary protobuf messages (subprotocol `signcast.v1.proto`).

use std::pin::Pin;

use futures_util::{SinkExt, Stream, StreamExt};
use prost::Message as _;
use signcast_proto::v1::{self, session_command::Command, signcast_client::SigncastClient};
use tokio_tungstenite::tungstenite::{self, client::IntoClientRequest, http::HeaderValue};
use tonic::transport::Channel;

use crate::ClientError;

/// Subprotocol for binary protobuf messages on the WebSocket endpoint.
pub const PROTO_SUBPROTOCOL: &str = "signcast.v1.proto";

/// A stream of server events, whatever the transport.
pub type EventStream = Pin<Box<dyn Stream<Item = Result<v1::StreamEvent, ClientError>> + Send>>;

/// A gRPC connection to a signcast server.
#[derive(Debug, Clone)]
pub struct Client {
    grpc: SigncastClient<Channel>,
}

impl Client {
    /// Connect to `url`, e.g. `http://127.0.0.1:50051`.
    ///
    /// # Errors
    /// [`ClientError::Connect`] when the address is malformed or nothing answers.
    pub async fn connect(url: &str) -> Result<Client, ClientError> {
        let grpc = SigncastClient::connect(url.to_string())
            .await
            .map_err(|e| ClientError::Connect(format!("{url}: {e}")))?;
        // Avatars are a few MB: lift tonic's 4 MB default.
        Ok(Client {
            grpc: grpc.max_decoding_message_size(256 << 20),
        })
    }

    /// The avatars the server holds.
    ///
    /// # Errors
    /// [`ClientError::Rpc`] from the server.
    pub async fn list_avatars(&mut self) -> Result<Vec<v1::AvatarSummary>, ClientError> {
        Ok(self
            .grpc
            .list_avatars(v1::ListAvatarsRequest {})
            .await?
            .into_inner()
            .avatars)
    }

    /// One avatar's rig and glb.
    ///
    /// # Errors
    /// [`ClientError::Rpc`] from the server (e.g. unknown avatar).
    pub async fn avatar(&mut self, name: &str) -> Result<v1::AvatarAsset, ClientError> {
        let req = v1::GetAvatarRequest {
            name: name.to_string(),
            skip_glb: false,
        };
        Ok(self.grpc.get_avatar(req).await?.into_inner())
    }

    /// One avatar's rig only (no glb).
    ///
    /// # Errors
    /// [`ClientError::Rpc`] from the server (e.g. unknown avatar).
    pub async fn rig(&mut self, name: &str) -> Result<v1::AvatarAsset, ClientError> {
        let req = v1::GetAvatarRequest {
            name: name.to_string(),
            skip_glb: true,
        };
        Ok(self.grpc.get_avatar(req).await?.into_inner())
    }

    /// Stream the animation of a SiGML document.
    ///
    /// # Errors
    /// [`ClientError::Rpc`] when the server refuses the request.
    pub async fn stream(
        &mut self,
        avatar: &str,
        sigml: &str,
        options: v1::StreamOptions,
    ) -> Result<EventStream, ClientError> {
        let req = v1::StreamRequest {
            avatar: avatar.to_string(),
            sigml: sigml.to_string(),
            options: Some(options),
        };
        let events = self.grpc.stream(req).await?.into_inner();
        Ok(Box::pin(events.map(|r| r.map_err(ClientError::from))))
    }
}

/// Sends session commands on an open WebSocket session.
#[derive(Debug, Clone)]
pub struct SessionSender {
    tx: tokio::sync::mpsc::UnboundedSender<v1::SessionCommand>,
}

impl SessionSender {
    /// Queue a command (enqueue, pause, seek, …).
    ///
    /// # Errors
    /// [`ClientError::Closed`] when the session has ended.
    pub fn send(&self, command: Command) -> Result<(), ClientError> {
        self.tx
            .send(v1::SessionCommand {
                command: Some(command),
            })
            .map_err(|_| ClientError::Closed)
    }
}

/// Open a WebSocket session at `url` (e.g. `ws://127.0.0.1:8080/v1/stream`) with binary
/// protobuf messages, send `start`, and return a command sender and the event stream.
///
/// # Errors
/// [`ClientError::Connect`] when the upgrade fails (the server answers 429 when all stream
/// slots are taken).
pub async fn websocket_session(
    url: &str,
    start: v1::SessionStart,
) -> Result<(SessionSender, EventStream), ClientError> {
    let mut req = url
        .into_client_request()
        .map_err(|e| ClientError::Connect(format!("{url}: {e}")))?;
    req.headers_mut().insert(
        "sec-websocket-protocol",
        HeaderValue::from_static(PROTO_SUBPROTOCOL),
    );
    let (ws, resp) = tokio_tungstenite::connect_async(req)
        .await
        .map_err(|e| ClientError::Connect(format!("{url}: {e}")))?;
    let agreed = resp
        .headers()
        .get("sec-websocket-protocol")
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v == PROTO_SUBPROTOCOL);
    if !agreed {
        return Err(ClientError::Connect(format!(
            "{url}: the server did not accept subprotocol {PROTO_SUBPROTOCOL}"
        )));
    }
    let (mut sink, stream) = ws.split();
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel::<v1::SessionCommand>();
    let first = v1::SessionCommand {
        command: Some(Command::Start(start)),
    };
    sink.send(tungstenite::Message::Binary(first.encode_to_vec().into()))
        .await
        .map_err(|e| ClientError::Connect(format!("{url}: sending start: {e}")))?;
    tokio::spawn(async move {
        while let Some(cmd) = rx.recv().await {
            if sink
                .send(tungstenite::Message::Binary(cmd.encode_to_vec().into()))
                .await
                .is_err()
            {
                break;
            }
        }
        let _ = sink.close().await;
    });
    let events = stream.filter_map(|msg| async move {
        match msg {
            Ok(tungstenite::Message::Binary(b)) => Some(
                v1::StreamEvent::decode(b)
                    .map_err(|e| ClientError::Protocol(format!("not a StreamEvent: {e}"))),
            ),
            Ok(tungstenite::Message::Text(t)) => Some(Err(ClientError::Protocol(format!(
                "text message on a binary session: {}",
                t.as_str()
            )))),
            Ok(_) => None,
            Err(tungstenite::Error::ConnectionClosed) => None,
            Err(e) => Some(Err(ClientError::Protocol(format!("websocket: {e}")))),
        }
    });
    Ok((SessionSender { tx }, Box::pin(events)))
}
