# Multi-stage build of sphd (the server) and sph (the CLI).
#   docker build -f docker/Dockerfile -t sphd .
FROM rust:1.88-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked -p sph-server -p sph-client \
 && strip target/release/sphd target/release/sph

FROM debian:bookworm-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates curl \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --home /data sph \
 && mkdir -p /data && chown sph /data
COPY --from=build /src/target/release/sphd /src/target/release/sph /usr/local/bin/
COPY --from=build /src/cases /usr/share/sph/cases
USER sph
VOLUME /data
EXPOSE 8080
ENV SPHD_BIND=0.0.0.0:8080 SPHD_DATA=/data
HEALTHCHECK --interval=10s --timeout=3s --retries=3 CMD curl -fsS http://127.0.0.1:8080/v1/health || exit 1
ENTRYPOINT ["sphd"]
