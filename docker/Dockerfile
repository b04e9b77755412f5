# syntax=docker/dockerfile:1
# signcast: multi-stage build. Written and checked by reading only (no Docker engine on the
# development machines); build from the repository root:
#   docker build -f docker/Dockerfile -t signcast .
FROM rust:1.95-slim-bookworm AS build
# nasm: openh264's assembly (the renderer's H.264 encoder); pkg-config for -sys crates.
RUN apt-get update \
 && apt-get install -y --no-install-recommends nasm pkg-config \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/src/target \
    cargo build --profile dist --locked -p signcast \
 && install -D target/dist/signcast /out/signcast

FROM debian:bookworm-slim AS runtime
# mesa-vulkan-drivers: lavapipe, the CPU Vulkan driver the offscreen renderer uses;
# ca-certificates for outgoing TLS, tini as PID 1 so SIGTERM reaches the server.
RUN apt-get update \
 && apt-get install -y --no-install-recommends mesa-vulkan-drivers ca-certificates tini \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /srv/signcast signcast \
 && mkdir -p /srv/signcast/avatars /tmp/xdg && chown signcast /tmp/xdg && chmod 0700 /tmp/xdg
COPY --from=build /out/signcast /usr/local/bin/signcast
# The repository's CC0 default avatar. Other avatars are mounted at run time (a folder of
# avatar folders plus COMMON/), e.g. -v /path/to/avatars:/srv/signcast/extra:ro and
# SIGNCAST_AVATARS=/srv/signcast/avatars,/srv/signcast/extra.
COPY avatars/ /srv/signcast/avatars/
WORKDIR /srv/signcast
USER signcast
ENV SIGNCAST_HTTP=0.0.0.0:8080 \
    SIGNCAST_GRPC=0.0.0.0:50051 \
    SIGNCAST_AVATARS=/srv/signcast/avatars \
    XDG_RUNTIME_DIR=/tmp/xdg \
    RUST_LOG=info
EXPOSE 8080 50051
HEALTHCHECK --interval=10s --timeout=2s --retries=3 \
  CMD ["/bin/bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/8080 && printf 'GET /healthz HTTP/1.0\\r\\n\\r\\n' >&3 && grep -q '200' <&3"]
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/signcast"]
CMD ["serve"]
