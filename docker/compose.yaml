# docker compose -f docker/compose.yaml up -d
services:
  sphd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: sphd:latest
    ports:
      - "8080:8080"
    environment:
      SPHD_BIND: 0.0.0.0:8080
      SPHD_DATA: /data
      SPHD_MAX_JOBS: "1"
      # A bearer token for every request but /v1/health (docs/security.md); better as a file:
      # SPHD_TOKEN_FILE: /run/secrets/sphd_token
      SPHD_SHUTDOWN_GRACE_SECONDS: "10"
    volumes:
      - sph-data:/data
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/v1/health"]
      interval: 10s
      timeout: 3s
      retries: 3
    restart: unless-stopped
    # Longer than SPHD_SHUTDOWN_GRACE_SECONDS, so that running jobs close their recordings
    # before Docker sends SIGKILL.
    stop_grace_period: 30s

volumes:
  sph-data:
