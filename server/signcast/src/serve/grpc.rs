//! The gRPC service (tonic), over the same state as HTTP.

use std::future::Future;
use std::pin::Pin;

use futures_util::{Stream, StreamExt};
use signcast_proto::v1::{
    self,
    signcast_server::{Signcast, SigncastServer},
};
use tokio::net::TcpListener;
use tokio_stream::wrappers::{ReceiverStream, TcpListenerStream};
use tonic::{Request, Response, Status, Streaming};

use super::App;
use super::errors::{ApiError, Kind};
use super::session::{Session, find_avatar, start_stream, synthesize};
use super::streaming::check_fps;
use super::wire::Plan;

type EventStream = Pin<Box<dyn Stream<Item = Result<v1::StreamEvent, Status>> + Send>>;
type RenderStream = Pin<Box<dyn Stream<Item = Result<v1::RenderChunk, Status>> + Send>>;

#[derive(Debug, Clone)]
pub struct Service {
    app: App,
}

pub async fn serve(
    app: App,
    listener: TcpListener,
    shutdown: impl Future<Output = ()>,
) -> Result<(), tonic::transport::Error> {
    let decode_limit = app
        .limits
        .max_sigml_bytes
        .saturating_mul(2)
        .saturating_add(64 * 1024);
    let timeout = app.limits.request_timeout;
    // Frames are small and time-critical: no Nagle delay (the builder's tcp_nodelay only
    // applies to listeners it binds itself).
    let incoming = TcpListenerStream::new(listener).map(|conn| {
        conn.and_then(|tcp| {
            tcp.set_nodelay(true)?;
            Ok(tcp)
        })
    });
    let svc = SigncastServer::new(Service { app })
        .max_decoding_message_size(decode_limit)
        .max_encoding_message_size(256 << 20);
    tonic::transport::Server::builder()
        .timeout(timeout)
        .add_service(svc)
        .serve_with_incoming_shutdown(incoming, shutdown)
        .await
}

impl Service {
    fn record<T>(&self, route: &str, r: Result<T, ApiError>) -> Result<T, Status> {
        let code = match &r {
            Ok(_) => tonic::Code::Ok,
            Err(e) => e.grpc_code(),
        };
        self.app
            .metrics
            .request("grpc", route, &format!("{code:?}"));
        r.map_err(|e| e.to_status())
    }
}

fn events(rx: tokio::sync::mpsc::Receiver<v1::StreamEvent>) -> EventStream {
    Box::pin(ReceiverStream::new(rx).map(Ok))
}

#[tonic::async_trait]
impl Signcast for Service {
    async fn list_avatars(
        &self,
        _: Request<v1::ListAvatarsRequest>,
    ) -> Result<Response<v1::ListAvatarsResponse>, Status> {
        let reg = self.app.registry.snapshot();
        let avatars = reg.avatars.values().map(|a| a.summary()).collect();
        self.record(
            "ListAvatars",
            Ok(Response::new(v1::ListAvatarsResponse { avatars })),
        )
    }

    async fn get_avatar(
        &self,
        req: Request<v1::GetAvatarRequest>,
    ) -> Result<Response<v1::AvatarAsset>, Status> {
        let req = req.into_inner();
        let r = async {
            let avatar = find_avatar(&self.app, &req.name)?;
            let with_glb = !req.skip_glb;
            tokio::task::spawn_blocking(move || avatar.to_proto(with_glb))
                .await
                .map_err(|e| ApiError::internal(e.to_string()))?
                .map_err(|why| ApiError::new(Kind::Unimplemented, "glb_unavailable", why))
        }
        .await;
        self.record("GetAvatar", r.map(Response::new))
    }

    async fn animate(
        &self,
        req: Request<v1::AnimateRequest>,
    ) -> Result<Response<v1::Clip>, Status> {
        let req = req.into_inner();
        let r = async {
            let fps = check_fps(req.fps)?;
            let avatar = find_avatar(&self.app, &req.avatar)?;
            let clip = synthesize(&self.app, &avatar, req.sigml, fps).await?;
            let name = avatar.name.clone();
            tokio::task::spawn_blocking(move || Plan::new(clip, fps).to_proto(&name))
                .await
                .map_err(|e| ApiError::internal(e.to_string()))
        }
        .await;
        self.record("Animate", r.map(Response::new))
    }

    type StreamStream = EventStream;

    async fn stream(
        &self,
        req: Request<v1::StreamRequest>,
    ) -> Result<Response<EventStream>, Status> {
        let r = start_stream(&self.app, req.into_inner()).await;
        self.record("Stream", r.map(|rx| Response::new(events(rx))))
    }

    type SessionStream = EventStream;

    async fn session(
        &self,
        req: Request<Streaming<v1::SessionCommand>>,
    ) -> Result<Response<EventStream>, Status> {
        let mut commands = req.into_inner();
        let first = match commands.next().await {
            Some(Ok(c)) => c,
            Some(Err(status)) => return Err(status),
            None => {
                return self.record(
                    "Session",
                    Err(ApiError::invalid("the session sent no commands")),
                );
            }
        };
        let r = Session::start(&self.app, first).await;
        let (session, rx) = match r {
            Ok(s) => s,
            Err(e) => return self.record("Session", Err(e)),
        };
        tokio::spawn(async move {
            while let Some(Ok(cmd)) = commands.next().await {
                if session.command(cmd).await.is_err() {
                    break;
                }
            }
            // Dropping the session closes the control channel: the stream plays out its queue.
        });
        self.record("Session", Ok(Response::new(events(rx))))
    }

    type RenderStream = RenderStream;

    async fn render(
        &self,
        req: Request<v1::RenderRequest>,
    ) -> Result<Response<RenderStream>, Status> {
        let r = super::render::grpc(&self.app, req.into_inner()).await;
        self.record(
            "Render",
            r.map(|rx| {
                let chunks: RenderStream =
                    Box::pin(ReceiverStream::new(rx).map(|c| c.map_err(|e| e.to_status())));
                Response::new(chunks)
            }),
        )
    }
}
