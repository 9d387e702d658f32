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
      # SPHD_TOKEN: change-me   # require a bearer token on mutating endpoints
    volumes:
      - sph-data:/data
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/v1/health"]
      interval: 10s
      timeout: 3s
      retries: 3
    restart: unless-stopped

volumes:
  sph-data:
