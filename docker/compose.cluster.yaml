# A cluster of sphd (docs/cluster.md): three NATS servers with JetStream, clustered by routes,
# each with its own file store, and three sphd nodes sharing their jobs through them, every
# stream, bucket and object store replicated on all three NATS servers.
#   docker compose -f docker/compose.cluster.yaml up -d --build
#   sph --server http://127.0.0.1:8081 nodes      # any node serves any request: 8081-8083
# Losing one NATS server or one sphd node loses no work; NATS needs two of its three up to
# accept writes.

x-nats: &nats
  image: nats:2.9
  restart: unless-stopped
  # Clients on 4222, routes between the servers on 6222, monitoring (/healthz) on 8222; none
  # is published on the host: only the sphd nodes talk to NATS.
  expose: ["4222", "6222", "8222"]

x-sphd: &sphd
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: sphd:latest
  depends_on: [nats1, nats2, nats3]
  environment:
    SPHD_BIND: 0.0.0.0:8080
    SPHD_DATA: /data
    SPHD_MAX_JOBS: "1"
    SPHD_SHUTDOWN_GRACE_SECONDS: "10"
    # A bearer token for every request but /v1/health (docs/security.md); better as a file:
    # SPHD_TOKEN_FILE: /run/secrets/sphd_token
  healthcheck:
    test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/v1/health"]
    interval: 10s
    timeout: 3s
    retries: 3
  # A node exits when NATS has not answered within 30 s of its start (or JetStream has no
  # leader yet to create the streams): it is started again.
  restart: unless-stopped
  # Longer than SPHD_SHUTDOWN_GRACE_SECONDS, so that a stopped node hands its running jobs
  # back at a checkpoint before Docker sends SIGKILL.
  stop_grace_period: 30s

services:
  nats1:
    <<: *nats
    command:
      - --server_name=nats1
      - --jetstream
      - --store_dir=/data
      - --cluster_name=sph
      - --cluster=nats://0.0.0.0:6222
      # All three servers' routes; a server skips the one to itself.
      - --routes=nats://nats1:6222,nats://nats2:6222,nats://nats3:6222
      - --http_port=8222
    volumes: [nats1-data:/data]
  nats2:
    <<: *nats
    command:
      - --server_name=nats2
      - --jetstream
      - --store_dir=/data
      - --cluster_name=sph
      - --cluster=nats://0.0.0.0:6222
      # All three servers' routes; a server skips the one to itself.
      - --routes=nats://nats1:6222,nats://nats2:6222,nats://nats3:6222
      - --http_port=8222
    volumes: [nats2-data:/data]
  nats3:
    <<: *nats
    command:
      - --server_name=nats3
      - --jetstream
      - --store_dir=/data
      - --cluster_name=sph
      - --cluster=nats://0.0.0.0:6222
      # All three servers' routes; a server skips the one to itself.
      - --routes=nats://nats1:6222,nats://nats2:6222,nats://nats3:6222
      - --http_port=8222
    volumes: [nats3-data:/data]

  sphd1:
    <<: *sphd
    command:
      - --cluster
      - nats://nats1:4222,nats://nats2:4222,nats://nats3:4222
      - --cluster-replicas
      - "3"
      - --node-name
      - sphd1
    ports: ["8081:8080"]
    volumes: [sphd1-data:/data]
  sphd2:
    <<: *sphd
    command:
      - --cluster
      - nats://nats1:4222,nats://nats2:4222,nats://nats3:4222
      - --cluster-replicas
      - "3"
      - --node-name
      - sphd2
    ports: ["8082:8080"]
    volumes: [sphd2-data:/data]
  sphd3:
    <<: *sphd
    command:
      - --cluster
      - nats://nats1:4222,nats://nats2:4222,nats://nats3:4222
      - --cluster-replicas
      - "3"
      - --node-name
      - sphd3
    ports: ["8083:8080"]
    volumes: [sphd3-data:/data]

volumes:
  nats1-data:
  nats2-data:
  nats3-data:
  sphd1-data:
  sphd2-data:
  sphd3-data:
