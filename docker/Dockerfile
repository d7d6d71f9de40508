# syntax=docker/dockerfile:1
# Mirage container images: one Dockerfile, two images, one compile.
#
#   docker build -f docker/Dockerfile --target server -t mirage-server .   # from the repo root
#   docker build -f docker/Dockerfile --target bridge -t mirage-bridge .
#
# (podman: add --format docker so that the HEALTHCHECK is kept; OCI images have none.)
# Stages:
#   build    Debian's dev packages; compiles mirage-server, mirage-bridge and the mirage CLI
#            (the bridge with its ROS 2 backend on Cyclone DDS, required: -DMIRAGE_WITH_ROS2=ON;
#            no ROS 1, tests, benchmarks or fuzzers; -march=x86-64-v3 so the binaries run on any
#            AVX2 machine, not only the build machine).
#   runtime-base  bookworm-slim + the libraries every binary links (gRPC, protobuf, spdlog), a
#            non-root user. Shared by both images, so its layers are stored once.
#   runtime  runtime-base + cairo and a font: the mirage CLI's pictures.
#   server   (runtime) mirage-server, the mirage CLI (its `health` command is the HEALTHCHECK;
#            `mirage render` draws pictures) and the shipped models, listening on 0.0.0.0:50051
#            (gRPC) and 0.0.0.0:9464 (/metrics).
#   bridge   (runtime-base) mirage-bridge alone, plus Cyclone DDS's runtime (libddsc0debian)
#            for its ROS 2 backend: `--robot ros2` talks to a robot's ROS 2 on either RMW
#            (rmw_fastrtps, rmw_cyclonedds), with no ROS 2 in the image. DDS discovery across
#            containers needs `--network host`, or Cyclone `Peers` in CYCLONEDDS_URI
#            (docs/bridge.md "ROS 2"); ROS_DOMAIN_ID picks the domain. The robot's image carries
#            no cairo and no fonts; a run's picture is drawn from its trajectory by `mirage
#            render --trajectory` (the server image's CLI, or any other). The BARN worlds (the
#            repository's data/barn) are not in this image: mount them at /data/barn
#            (docs/containers.md), or build docker/bridge-barn.Dockerfile on top.
# docs/containers.md explains every choice.

ARG DEBIAN_IMAGE=debian:bookworm-slim

# ---------------------------------------------------------------------------------------------
FROM ${DEBIAN_IMAGE} AS build
ARG DEBIAN_FRONTEND=noninteractive
# What scripts/install_deps.sh installs for the build, less ROS 1, Fast DDS (only the tests
# use it), the tests' and benchmarks' libraries and the tools; ccache makes a rebuild after a
# small change cheap (cache mount below). Cyclone DDS for the bridge's ROS 2 backend:
# cyclonedds-dev, and cyclonedds-tools for idlc (only Recommended by -dev, so named here).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      build-essential ccache cmake ninja-build pkg-config \
      libabsl-dev libeigen3-dev libspdlog-dev libcli11-dev \
      libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc \
      libcairo2-dev \
      cyclonedds-dev cyclonedds-tools \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /src
# Only what the three binaries are built from: a change to docs/, tests/ or bench/ keeps the
# cached compile layer.
COPY CMakeLists.txt ./
COPY cmake/ cmake/
COPY core/ core/
COPY proto/ proto/
COPY logging/ logging/
COPY server/ server/
COPY client/ client/
COPY robot_bridge/ robot_bridge/

ARG MIRAGE_ARCH=x86-64-v3
ARG MIRAGE_WERROR=OFF
ARG JOBS=2
# ccache keeps its files in the cache mount below. A build can point CCACHE_DIR at another
# cache instead (a bind mount: the container test passes the CI build's own, so that CI
# compiles each file once). The base dir (paths relative to /src) and the content check of
# the compiler make hits independent of where a tree is checked out and of file dates; the
# build folder sits two levels under the tree, as the presets' build/NAME folders do.
# ccache also hashes the locale (LANG, LC_*): the ci preset sets the same. The C launcher is
# for the one C file, idlc's ROS 2 message types. MIRAGE_WITH_ROS2=ON: a missing Cyclone DDS
# fails the build instead of leaving the bridge without its ROS 2 backend.
ARG CCACHE_DIR=/root/.cache/ccache
ENV CCACHE_BASEDIR=/src CCACHE_COMPILERCHECK=content LANG=C.UTF-8
RUN --mount=type=cache,target=/root/.cache/ccache \
    cmake -S . -B build/image -G Ninja \
      -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_C_COMPILER_LAUNCHER=ccache \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
      -DMIRAGE_ARCH=${MIRAGE_ARCH} \
      -DMIRAGE_WERROR=${MIRAGE_WERROR} \
      -DMIRAGE_WITH_ROS=OFF \
      -DMIRAGE_WITH_ROS2=ON \
      -DMIRAGE_WITH_PHYSICS=OFF \
      -DMIRAGE_BUILD_TESTS=OFF \
      -DMIRAGE_BUILD_BENCHMARKS=OFF \
      -DMIRAGE_BUILD_FUZZERS=OFF \
 && cmake --build build/image -j "${JOBS}" --target mirage-server mirage-bridge mirage \
 && mkdir -p /out \
 && cp build/image/server/mirage-server build/image/robot_bridge/mirage-bridge build/image/client/mirage /out/ \
 && strip --strip-unneeded /out/* \
 && (ccache --show-stats || true) \
 && rm -rf build/image

# ---------------------------------------------------------------------------------------------
FROM ${DEBIAN_IMAGE} AS runtime-base
ARG DEBIAN_FRONTEND=noninteractive
# The shared libraries every binary links (ldd), by their Debian runtime package names:
#   gRPC (libgrpc++1.51 -> libgrpc29, libabsl20220623, libre2-9, libc-ares2, libssl3),
#   protobuf (libprotobuf32) and spdlog (libspdlog1.10 -> libfmt9).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libspdlog1.10 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /nonexistent --no-create-home \
      --shell /usr/sbin/nologin mirage
LABEL org.opencontainers.image.title="mirage" \
      org.opencontainers.image.description="Mirage: hallucination-trained local planners over gRPC"

# ---------------------------------------------------------------------------------------------
FROM runtime-base AS runtime
ARG DEBIAN_FRONTEND=noninteractive
# The mirage CLI's pictures: cairo (libcairo2) and the font their text uses (fonts-dejavu-core).
RUN apt-get update \
 && apt-get install -y --no-install-recommends libcairo2 fonts-dejavu-core \
 && rm -rf /var/lib/apt/lists/*

# ---------------------------------------------------------------------------------------------
FROM runtime AS server
COPY --from=build /out/mirage-server /out/mirage /usr/local/bin/
COPY models/*.model /usr/share/mirage/models/
COPY docker/server.textproto /etc/mirage/server.textproto
USER mirage:mirage
WORKDIR /nonexistent
# 50051: gRPC (mirage.v1.Planner, grpc.health.v1, reflection); 9464: Prometheus /metrics and
# /healthz.
EXPOSE 50051 9464
# The standard gRPC health check, by the CLI in the image (Kubernetes uses its native grpc
# probe instead: deploy/k8s/).
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["mirage", "health", "-s", "127.0.0.1:50051", "--timeout", "2"]
# SIGTERM: NOT_SERVING, then calls in flight get drain_timeout_s (5 s), then exit 0.
STOPSIGNAL SIGTERM
ENTRYPOINT ["mirage-server", "--config", "/etc/mirage/server.textproto"]

# ---------------------------------------------------------------------------------------------
FROM runtime-base AS bridge
ARG DEBIAN_FRONTEND=noninteractive
# The ROS 2 backend's Cyclone DDS (libddsc0debian; it pulls the iceoryx runtime it links and
# libssl3, already here for gRPC). Here and not in runtime-base: the server never links DDS.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libddsc0debian \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /out/mirage-bridge /usr/local/bin/
# The simulated robot reads $MIRAGE_BARN_DIR/worlds/world_NNN.txt and
# $MIRAGE_BARN_DIR/containment_walls.txt: mount the BARN folder at /data/barn (read-only).
ENV MIRAGE_BARN_DIR=/data/barn
# /out: trajectories (--trajectory /out/...); owned by the non-root user so that a fresh named
# volume mounted there is writable.
RUN mkdir -p /data /out && chown mirage:mirage /out
USER mirage:mirage
WORKDIR /out
STOPSIGNAL SIGTERM
ENTRYPOINT ["mirage-bridge"]
CMD ["--help"]
