# samp-server image: build on debian:bookworm, run on debian:bookworm-slim as
# a non-root user. Build:  docker build -t samp-server:0.2.0 .
# Run:   docker run -p 50051:50051 samp-server:0.2.0
FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/
RUN scripts/install-deps.sh build
COPY . .
RUN cmake --preset release -DSAMP_BUILD_TESTS=OFF -DSAMP_BUILD_BENCHMARKS=OFF \
 && cmake --build --preset release --target samp-server samp-healthcheck \
 && install -D -m 0755 build/release/server/samp-server /out/samp-server \
 && install -D -m 0755 build/release/server/samp-healthcheck /out/samp-healthcheck \
 && install -D -m 0644 -t /out/models models/motionnet.safetensors models/goalnet.safetensors

FROM debian:bookworm-slim
LABEL org.opencontainers.image.title="samp-server" \
      org.opencontainers.image.version="0.2.0" \
      org.opencontainers.image.description="SAMP scene-aware motion synthesis gRPC service"
# The runtime packages are listed once, in scripts/runtime-packages.txt;
# tests/deploy checks that they cover every library samp-server links.
COPY scripts/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(grep -v '^#' /tmp/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin samp
COPY --from=build /out/samp-server /out/samp-healthcheck /usr/local/bin/
# The shipped networks (models/*.md: our own data, shippable); the server
# loads them once at start.
COPY --from=build /out/models /opt/samp/models
USER 10001
EXPOSE 50051
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["/usr/local/bin/samp-healthcheck", "--address=127.0.0.1:50051", "--service=samp.v1.MotionService"]
ENTRYPOINT ["/usr/local/bin/samp-server", "--host=0.0.0.0", "--port=50051", "--models_dir=/opt/samp/models"]
