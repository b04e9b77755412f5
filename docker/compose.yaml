# Local run: docker compose -f docker/compose.yaml up --build
# (Checked by reading; no Docker engine on the development machines.)
services:
  signcast:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: signcast:latest
    ports:
      - "8080:8080"     # HTTP/JSON, WebSocket, /metrics, /healthz, /readyz
      - "50051:50051"   # gRPC
    environment:
      SIGNCAST_HTTP: 0.0.0.0:8080
      SIGNCAST_GRPC: 0.0.0.0:50051
      SIGNCAST_AVATARS: /srv/signcast/avatars
      SIGNCAST_MAX_STREAMS: "2000"
      SIGNCAST_SHUTDOWN_GRACE: "10"
      # SIGNCAST_ADMIN_KEYS: change-me-long-key    # enables POST /v1/admin/reload
      RUST_LOG: info
    # More avatars: mount a folder of avatar folders (plus COMMON/) and list it:
    # volumes:
    #   - ./my-avatars:/srv/signcast/extra:ro
    # and SIGNCAST_AVATARS: /srv/signcast/avatars,/srv/signcast/extra
    stop_signal: SIGTERM
    stop_grace_period: 15s   # more than SIGNCAST_SHUTDOWN_GRACE
    ulimits:
      nofile: { soft: 65536, hard: 65536 }   # one descriptor per stream
    restart: unless-stopped
