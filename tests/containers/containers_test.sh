#!/usr/bin/env bash
# The container images end to end, with podman on this machine (docs/containers.md, "These machines"):
#  1. installs podman, buildah, podman-compose, runc and debootstrap when missing;
#  2. makes the base image debian:bookworm-slim without a registry: debootstrap (minbase) from
#     the mirror that this machine's apt sources name, trimmed as Debian's -slim images are, and
#     imported under that name, so that the Dockerfile's FROM line stays as users expect
#     (kept in podman's storage and as a tarball in the cache folder for the next run);
#  3. lints docker/compose.yaml and deploy/k8s/ (lint_k8s.sh);
#  4. builds the server and bridge images (docker/Dockerfile, --pull=never, layer cache and
#     ccache kept between runs) and the bridge image with the BARN worlds baked in;
#  5. checks the images: no compilers, a non-root user, no missing library, the HEALTHCHECK,
#     no cairo and no fonts in the bridge image, Cyclone DDS linked by the bridge and absent
#     from the server image, the Kubernetes ConfigMap's server config accepted by the server;
#     then the bridge's ROS 2 backend in its image: `--robot ros2` on the container's loopback
#     (--network none, inline CYCLONEDDS_URI, ROS_DOMAIN_ID=42) comes up and exits 0 on
#     SIGTERM, and the built-in robots include ros2;
#  6. starts the compose stack's three server replicas, waits for their gRPC health, lets the
#     bridge drive the simulated robot (real time) through a BARN world against all three,
#     kills one replica during the drive and checks that the robot still reaches the goal;
#     draws the run's picture from the bridge's trajectory with the server image's CLI
#     (`mirage render --trajectory`);
#  7. plays the Kubernetes manifests with podman kube play (kube_play_test.sh): the server
#     replicas with their probes answered, the example bridge Job driving to its goal;
#  8. tears everything down (also on failure) and prints the durations and the image sizes.
# Ends with "containers_test: N passed, N failed"; exits non-zero on any failure.
#
# Usage: tests/containers/containers_test.sh [--host-build DIR] [--fresh-base] [--no-cache] [--keep]
#   --host-build DIR  compile the images' binaries with the options of the host build DIR
#                     (its MIRAGE_ARCH and MIRAGE_WERROR) and with its ccache: after a build
#                     with the ci preset (ccache, base dir = the tree), every compile of the
#                     image build is a cache hit. scripts/test.sh passes build/ci. The images
#                     are then for this machine's CPU (MIRAGE_ARCH=native), not x86-64-v3.
#   --fresh-base      debootstrap the base image again even when one is cached
#   --no-cache        build the images without podman's layer cache (ccache stays)
#   --keep            leave the compose stack running (then: podman-compose -p mirage-ct down -v)
# Environment:
#   MIRAGE_CONTAINERS_CACHE  cache folder (default /var/cache/mirage-containers)
#   MIRAGE_BARN_DIR          the BARN folder (default the repository's data/barn)
#   MIRAGE_WORLD             the world the bridge drives (default 1)
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT="$PWD"

FRESH_BASE=0
NO_CACHE=()
KEEP=0
HOST_BUILD=""
while [ $# -gt 0 ]; do
  arg="$1"; shift
  case "$arg" in
    --host-build)
      [ $# -gt 0 ] || { echo "containers_test: --host-build needs a folder" >&2; exit 2; }
      HOST_BUILD="$1"; shift ;;
    --fresh-base) FRESH_BASE=1 ;;
    --no-cache) NO_CACHE=(--no-cache) ;;
    --keep) KEEP=1 ;;
    -h|--help) sed -n '2,/^set -euo pipefail/p' "$0" | sed '$d'; exit 0 ;;
    *) echo "containers_test: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

CACHE="${MIRAGE_CONTAINERS_CACHE:-/var/cache/mirage-containers}"
MIRAGE_BARN_DIR="$(cd "${MIRAGE_BARN_DIR:-$ROOT/data/barn}" && pwd)"
export MIRAGE_BARN_DIR
export MIRAGE_WORLD="${MIRAGE_WORLD:-1}"
BASE_IMAGE=docker.io/library/debian:bookworm-slim
SERVER_IMAGE=localhost/mirage-server:latest
BRIDGE_IMAGE=localhost/mirage-bridge:latest
BARN_IMAGE=localhost/mirage-bridge-barn:latest
BUILD_IMAGE=localhost/mirage-build:latest  # the build stage, kept as the layer cache
PROJECT=mirage-ct
COMPOSE=(podman-compose -p "$PROJECT" -f docker/compose.yaml)
OUT="$ROOT/out/containers"
mkdir -p "$OUT"
# crun and the default ulimits fail on these machines (docs/containers.md); harmless elsewhere.
export CONTAINERS_CONF="$ROOT/tests/containers/containers.conf"

passed=0
failed=0
TIMES=()
T0=$(date +%s)
ok() { echo "containers_test: ok   $*"; passed=$((passed + 1)); }
fail() { echo "containers_test: FAIL $*" >&2; failed=$((failed + 1)); }
die() { fail "$*"; exit 1; }
phase_start() { PHASE="$1"; PHASE_T=$(date +%s); echo "== $1"; }
phase_end() { TIMES+=("$(printf '%-30s %5d s' "$PHASE" $(( $(date +%s) - PHASE_T )))"); }
mb() { awk -v b="$1" 'BEGIN { printf "%.1f MB", b / 1e6 }'; }
image_size() { podman image inspect --format '{{.Size}}' "$1"; }

STACK_UP=0
report() {
  local status=$?
  if [ "$STACK_UP" -eq 1 ]; then
    for c in $(podman ps -a --format '{{.Names}}' --filter "label=io.podman.compose.project=$PROJECT"); do
      podman logs "$c" >"$OUT/$c.log" 2>&1 || true
    done
    if [ "$KEEP" -eq 0 ]; then
      phase_start "teardown"
      "${COMPOSE[@]}" down -v -t 10 >"$OUT/compose-down.log" 2>&1 || true
      podman ps -aq --filter "label=io.podman.compose.project=$PROJECT" | xargs -r podman rm -f >/dev/null 2>&1 || true
      podman volume rm -f "${PROJECT}_bridge-out" >/dev/null 2>&1 || true
      podman network rm -f "${PROJECT}_default" >/dev/null 2>&1 || true
      phase_end
    fi
  fi
  [ -n "${SCRATCH:-}" ] && rm -rf "$SCRATCH"
  echo
  echo "containers_test: durations"
  for t in "${TIMES[@]}"; do echo "  $t"; done
  printf '  %-30s %5d s\n' total $(( $(date +%s) - T0 ))
  if command -v podman >/dev/null; then
    echo "containers_test: image sizes (uncompressed, as podman images shows them)"
    local base=0 s
    base=$(image_size "$BASE_IMAGE" 2>/dev/null || echo 0)
    for img in "$BASE_IMAGE" "$SERVER_IMAGE" "$BRIDGE_IMAGE" "$BARN_IMAGE"; do
      s=$(image_size "$img" 2>/dev/null) || continue
      if [ "$img" = "$BASE_IMAGE" ]; then printf '  %-44s %s\n' "$img" "$(mb "$s")"
      else printf '  %-44s %s (%s over the base)\n' "$img" "$(mb "$s")" "$(mb $((s - base)))"; fi
    done
  fi
  [ "$status" -ne 0 ] && [ "$failed" -eq 0 ] && failed=1
  echo "containers_test: $passed passed, $failed failed"
  [ "$failed" -eq 0 ] || exit 1
  exit "$status"
}
trap report EXIT
SCRATCH="$(mktemp -d)"

# --- 1. tools ------------------------------------------------------------------------------
phase_start "install tools"
missing=()
for p in podman buildah podman-compose runc debootstrap curl; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep "install ok installed" >/dev/null || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # With recommends: podman's networking (netavark, aardvark-dns), slirp4netns, fuse-overlayfs.
  apt-get install -y -qq "${missing[@]}" >"$OUT/apt.log" 2>&1 ||
    { tail -20 "$OUT/apt.log" >&2; die "apt-get install ${missing[*]}"; }
fi
[ -d "$MIRAGE_BARN_DIR/worlds" ] || die "no BARN worlds in $MIRAGE_BARN_DIR (set MIRAGE_BARN_DIR)"
phase_end

# --- 2. the base image ---------------------------------------------------------------------
# The Debian mirror of this machine's apt sources (deb822 .sources, else one-line .list):
# read at run time, never written into the project.
debian_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -r "$f" ] || continue
    awk 'BEGIN { RS = ""; FS = "\n" }
      { types = ""; uris = ""; suites = ""
        for (i = 1; i <= NF; i++) {
          if ($i ~ /^#/) continue
          if ($i ~ /^Types:/) types = $i
          if ($i ~ /^URIs:/) uris = $i
          if ($i ~ /^Suites:/) suites = $i
        }
        if (types ~ /[ \t]deb([ \t]|$)/ && suites ~ /[ \t]bookworm([ \t]|$)/) {
          sub(/^URIs:[ \t]*/, "", uris); split(uris, u, /[ \t]+/); print u[1]; exit
        } }' "$f"
  done | head -n1 | grep . && return 0
  cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
    awk '$1 == "deb" { i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
                       if ($(i + 1) == "bookworm") { print $i; exit } }' | grep .
}
# What Debian's own -slim images drop (debuerreotype-slimify): documentation, man pages,
# locales, apt lists and caches; dpkg keeps them out of later installs too.
slim_rootfs() {
  local r="$1"
  cat >"$r/etc/dpkg/dpkg.cfg.d/docker" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/lintian/overrides/*
path-exclude /usr/share/locale/*
path-exclude /usr/share/man/*
EOF
  cat >"$r/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
  printf 'Acquire::GzipIndexes "true";\nAcquire::CompressionTypes::Order:: "gz";\n' \
    >"$r/etc/apt/apt.conf.d/docker-gzip-indexes"
  printf 'APT::AutoRemove::SuggestsImportant "false";\n' \
    >"$r/etc/apt/apt.conf.d/docker-autoremove-suggests"
  find "$r/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
  find "$r/usr/share/doc" -mindepth 1 -type d -empty -delete
  rm -rf "$r"/usr/share/{groff,info,linda,lintian/overrides,locale,man}/* \
    "$r"/var/lib/apt/lists/* "$r"/var/cache/apt/* "$r"/var/log/*.log "$r"/var/log/apt/* \
    "$r"/tmp/* "$r"/var/tmp/*
}
import_base() {  # TARBALL
  podman import --change 'CMD ["/bin/bash"]' \
    --change 'LABEL org.mirage.base="debootstrap bookworm minbase, slimmed"' \
    "$1" "$BASE_IMAGE" >/dev/null
}
phase_start "base image"
BASE_TAR="$CACHE/debian-bookworm-slim.rootfs.tar"
if [ "$FRESH_BASE" -eq 1 ]; then
  rm -f "$BASE_TAR"
  podman image rm -f "$BASE_IMAGE" >/dev/null 2>&1 || true
fi
if podman image exists "$BASE_IMAGE"; then
  echo "$BASE_IMAGE: in podman's storage"
elif [ -s "$BASE_TAR" ]; then
  echo "$BASE_IMAGE: imported from $BASE_TAR"
  import_base "$BASE_TAR"
else
  MIRROR="$(debian_mirror)" || die "no Debian bookworm mirror in /etc/apt/sources.list.d/"
  ROOTFS="$SCRATCH/rootfs"
  echo "$BASE_IMAGE: debootstrap --variant=minbase bookworm (the apt sources' mirror)"
  debootstrap --variant=minbase bookworm "$ROOTFS" "$MIRROR" >"$OUT/debootstrap.log" 2>&1 ||
    { tail -20 "$OUT/debootstrap.log" >&2; die "debootstrap"; }
  slim_rootfs "$ROOTFS"
  mkdir -p "$CACHE"
  tar --numeric-owner -C "$ROOTFS" -cf "$BASE_TAR.tmp" . && mv "$BASE_TAR.tmp" "$BASE_TAR"
  rm -rf "$ROOTFS"
  import_base "$BASE_TAR"
fi
podman run --rm "$BASE_IMAGE" sh -c 'grep -q "^12" /etc/debian_version' ||
  die "the base image does not run"
ok "base image $BASE_IMAGE ($(mb "$(image_size "$BASE_IMAGE")"))"
phase_end

# --- 3. lint -------------------------------------------------------------------------------
phase_start "lint (lint_k8s.sh)"
if tests/containers/lint_k8s.sh >"$OUT/lint.log" 2>&1; then ok "$(tail -1 "$OUT/lint.log")"
else cat "$OUT/lint.log" >&2; fail "lint_k8s.sh"; fi
phase_end

# --- 4. build ------------------------------------------------------------------------------
BUILD_ARGS=()
CCACHE_HOST=""
if [ -n "$HOST_BUILD" ]; then
  cache_file="$HOST_BUILD/CMakeCache.txt"
  [ -f "$cache_file" ] || die "--host-build $HOST_BUILD: no CMakeCache.txt"
  cache_var() { sed -n "s/^$1:[A-Z]*=//p" "$cache_file"; }
  BUILD_ARGS+=(--build-arg "MIRAGE_ARCH=$(cache_var MIRAGE_ARCH)"
               --build-arg "MIRAGE_WERROR=$(cache_var MIRAGE_WERROR)")
  if [ "$(cache_var CMAKE_CXX_COMPILER_LAUNCHER)" = ccache ] && command -v ccache >/dev/null; then
    CCACHE_HOST="${CCACHE_DIR:-$(ccache -k cache_dir)}"
    mkdir -p "$CCACHE_HOST"
    BUILD_ARGS+=(--build-arg CCACHE_DIR=/ccache-host --volume "$CCACHE_HOST:/ccache-host")
  fi
  echo "compiling as $HOST_BUILD: ${BUILD_ARGS[*]}"
fi
ccache_count() {  # FIELD...: their sum in the host ccache's statistics
  CCACHE_DIR="$CCACHE_HOST" ccache --print-stats 2>/dev/null |
    awk -v want=" $* " 'index(want, " " $1 " ") { n += $2 } END { print n + 0 }'
}
build() {  # TARGET IMAGE [--no-cache]
  podman build --pull=never --format docker --layers "${BUILD_ARGS[@]}" "${@:3}" \
    --ignorefile docker/Dockerfile.dockerignore -f docker/Dockerfile --target "$1" -t "$2" . \
    >"$OUT/build-$1.log" 2>&1 || { tail -40 "$OUT/build-$1.log" >&2; die "podman build --target $1"; }
  ok "built $2 ($(mb "$(image_size "$2")"))"
}
phase_start "build server image"
if [ -n "$CCACHE_HOST" ]; then
  hits0=$(ccache_count direct_cache_hit preprocessed_cache_hit); misses0=$(ccache_count cache_miss)
fi
build server "$SERVER_IMAGE" "${NO_CACHE[@]}"
if [ -n "$CCACHE_HOST" ]; then
  hits=$(( $(ccache_count direct_cache_hit preprocessed_cache_hit) - hits0 ))
  misses=$(( $(ccache_count cache_miss) - misses0 ))
  echo "the image's compile: $hits files from $HOST_BUILD's ccache, $misses compiled"
fi
phase_end
phase_start "build bridge image"
build bridge "$BRIDGE_IMAGE"  # reuses the build and runtime stages just made
phase_end
# Tag the (cached) build stage, so that it is not dangling, and drop the dangling images of
# earlier runs: each source change would otherwise leave a 700 MB build stage behind.
podman build --pull=never --format docker --layers "${BUILD_ARGS[@]}" \
  --ignorefile docker/Dockerfile.dockerignore -f docker/Dockerfile --target build -t "$BUILD_IMAGE" . >"$OUT/build-build.log" 2>&1 ||
  { tail -20 "$OUT/build-build.log" >&2; die "podman build --target build"; }
podman image prune -f >/dev/null 2>&1 || true
phase_start "build bridge-barn image"
podman build --pull=never --format docker --layers --build-arg "BRIDGE_IMAGE=$BRIDGE_IMAGE" \
  -f docker/bridge-barn.Dockerfile -t "$BARN_IMAGE" "$MIRAGE_BARN_DIR" >"$OUT/build-barn.log" 2>&1 ||
  { tail -20 "$OUT/build-barn.log" >&2; die "podman build docker/bridge-barn.Dockerfile"; }
ok "built $BARN_IMAGE"
phase_end

# --- 5. image checks -----------------------------------------------------------------------
phase_start "image checks"
for img in "$SERVER_IMAGE" "$BRIDGE_IMAGE"; do
  compilers="$(podman run --rm --no-healthcheck --entrypoint sh "$img" -c \
    'command -v c++ g++ gcc cc clang clang++ cpp ld as || echo none')"
  [ "$compilers" = "none" ] && ok "$img: no compilers" || fail "$img: compilers: $compilers"
  uid="$(podman run --rm --no-healthcheck --entrypoint id "$img" -u)"
  [ "$uid" != "0" ] && ok "$img: runs as uid $uid" || fail "$img: runs as root"
  notfound="$(podman run --rm --no-healthcheck --entrypoint sh "$img" -c 'ldd /usr/local/bin/* | grep "not found" || true')"
  [ -z "$notfound" ] && ok "$img: every library found" || fail "$img: missing libraries: $notfound"
done
# The robot's image is lean: no cairo (nor the libraries only cairo pulls in) and no fonts;
# pictures are the CLI's, in the server image.
lean="$(podman run --rm --entrypoint sh "$BRIDGE_IMAGE" -c \
  'ls /usr/lib/x86_64-linux-gnu | grep -c -e cairo -e pixman -e fontconfig -e freetype;
   dpkg-query -W -f "\${Package}\n" | grep -c -e cairo -e "^fonts-" -e fontconfig;
   ls /usr/share/fonts 2>/dev/null | wc -l; command -v mirage | wc -l' | tr '\n' ' ')"
[ "$lean" = "0 0 0 0 " ] && ok "$BRIDGE_IMAGE: no cairo, no fonts, no mirage CLI" ||
  fail "$BRIDGE_IMAGE is not lean (cairo libraries, packages, fonts, CLI: $lean)"
# DDS is the bridge's alone (its ROS 2 backend): mirage-bridge links Cyclone DDS, and the
# server image neither links it nor carries it (libddsc0debian is in the bridge stage only).
dds="$(podman run --rm --entrypoint sh "$BRIDGE_IMAGE" -c \
  'ldd /usr/local/bin/mirage-bridge |
   awk "/libddsc|libiceoryx/ { printf \"%s%s \", \$1, (\$3 ~ /^\\// ? \"\" : \" (not found)\") }"')"
[[ "$dds" == *"libddsc.so.0debian "* && "$dds" != *"not found"* ]] &&
  ok "$BRIDGE_IMAGE: mirage-bridge links Cyclone DDS, found: ${dds% }" ||
  fail "$BRIDGE_IMAGE: mirage-bridge does not link Cyclone DDS, or it is not found (ldd: ${dds:-no libddsc})"
sdds="$(podman run --rm --no-healthcheck --entrypoint sh "$SERVER_IMAGE" -c \
  'ldd /usr/local/bin/* | grep -c libddsc; ls /usr/lib/x86_64-linux-gnu | grep -c -e libddsc -e iceoryx;
   dpkg-query -W -f "\${Package}\n" | grep -c -e cyclonedds -e libddsc -e iceoryx; true' | tr '\n' ' ')"
[ "$sdds" = "0 0 0 " ] && ok "$SERVER_IMAGE: no DDS (not linked, no libddsc, no package)" ||
  fail "$SERVER_IMAGE carries DDS (linked, libraries, packages: $sdds)"
podman run --rm --no-healthcheck --entrypoint sh "$SERVER_IMAGE" -c \
  'ls /usr/lib/x86_64-linux-gnu | grep -q cairo && ls /usr/share/fonts/truetype/dejavu | grep -q ttf' &&
  ok "$SERVER_IMAGE: cairo and the DejaVu fonts (the CLI's pictures)" ||
  fail "$SERVER_IMAGE: no cairo or no fonts for the CLI's pictures"
hc="$(podman image inspect --format '{{json .Config.Healthcheck}}' "$SERVER_IMAGE")"
case "$hc" in *mirage*health*) ok "server image HEALTHCHECK: mirage health" ;;
  *) fail "server image has no HEALTHCHECK ($hc)" ;; esac
worlds="$(podman run --rm --entrypoint sh "$BARN_IMAGE" -c 'ls /data/barn/worlds | wc -l')"
[ "$worlds" = "$(ls "$MIRAGE_BARN_DIR/worlds" | wc -l)" ] &&
  ok "bridge-barn image holds the $worlds worlds" || fail "bridge-barn image: $worlds worlds"
# The Kubernetes ConfigMap's server.textproto, as the server in the image reads it.
awk '/^  server.textproto: \|/ { on = 1; next } on && /^    / { sub(/^    /, ""); print; next }
     on && /^ *$/ { print ""; next } on { exit }' deploy/k8s/configmap.yaml >"$SCRATCH/k8s-server.textproto"
chmod 644 "$SCRATCH/k8s-server.textproto"
cid="$(podman run -d --no-healthcheck --read-only -v "$SCRATCH/k8s-server.textproto:/etc/mirage/server.textproto:ro" "$SERVER_IMAGE")"
for _ in $(seq 50); do
  podman logs "$cid" 2>/dev/null | grep "listening on" >/dev/null && break
  podman ps -q --filter "id=$cid" | grep . >/dev/null || break
  sleep 0.2
done
line="$(podman logs "$cid" 2>&1 | grep "listening on" || true)"
podman rm -f "$cid" >/dev/null 2>&1 || true
[[ "$line" == *"listening on 0.0.0.0:50051"* ]] && ok "deploy/k8s ConfigMap config: $line" ||
  fail "the server did not start with deploy/k8s/configmap.yaml's config"
phase_end

# --- 5b. the bridge's ROS 2 backend --------------------------------------------------------
# `--robot ros2` in the image: Cyclone DDS starts on the container's own loopback (--network
# none; the config of tests/robot_bridge/ros2/cyclonedds_loopback.xml, inline, as
# CYCLONEDDS_URI takes it), joins ROS_DOMAIN_ID's domain and creates ROS 2's topics; with no
# robot and no server it waits for a goal, and SIGTERM (podman stop) ends it with exit 0.
# Hardened as the compose file runs the bridge (read-only, no capabilities).
phase_start "bridge: ROS 2 backend"
ROS2_URI='<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
cid="$(podman run -d --network none --read-only --cap-drop ALL --security-opt no-new-privileges \
  -e "CYCLONEDDS_URI=$ROS2_URI" -e ROS_DOMAIN_ID=42 "$BRIDGE_IMAGE" \
  --robot ros2 --server 127.0.0.1:1)"
for _ in $(seq 100); do  # the bridge first waits 2 s for the (absent) server
  podman logs "$cid" 2>&1 | grep "ros2 robot up" >/dev/null && break
  podman ps -q --filter "id=$cid" | grep . >/dev/null || break
  sleep 0.2
done
sleep 0.5  # running, not only started: it must still be up when stopped
running="$(podman inspect --format '{{.State.Running}}' "$cid")"
podman stop -t 10 "$cid" >/dev/null
code="$(podman inspect --format '{{.State.ExitCode}}' "$cid")"
podman logs "$cid" >"$OUT/bridge-ros2.log" 2>&1 || true
podman rm -f "$cid" >/dev/null 2>&1 || true
line="$(grep "ros2 robot up" "$OUT/bridge-ros2.log" || true)"
[[ "$line" =~ (^| )domain=42( |$) && "$line" =~ (^| )cmd_vel=rt/cmd_vel( |$) ]] &&
  ok "bridge --robot ros2 in the image (--network none, ROS_DOMAIN_ID=42): ${line#*info  }" ||
  { tail -5 "$OUT/bridge-ros2.log" >&2; fail "bridge --robot ros2: no 'ros2 robot up' with domain=42 and cmd_vel=rt/cmd_vel (see $OUT/bridge-ros2.log)"; }
[ "$running" = true ] && [ "$code" = 0 ] &&
  ok "bridge --robot ros2 stayed up and exited 0 on SIGTERM" ||
  fail "bridge --robot ros2: running when stopped $running, exit $code (see $OUT/bridge-ros2.log)"
err="$(podman run --rm --network none "$BRIDGE_IMAGE" --robot nosuch 2>&1 || true)"
[[ "$err" == *"is not built in ("*ros2*")"* ]] && ok "bridge image's built-in robots include ros2: $err" ||
  fail "bridge image: ros2 not among the built-in robots: $err"
phase_end

# --- 6. the compose stack ------------------------------------------------------------------
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
for i in 1 2 3; do
  export "MIRAGE_GRPC_PORT_$i=$(free_port)" "MIRAGE_METRICS_PORT_$i=$(free_port)"
done
metrics_port() { local v="MIRAGE_METRICS_PORT_$1"; echo "${!v}"; }
plan_count() {  # REPLICA: Plan RPCs answered OK, from its /metrics on 127.0.0.1
  curl -sf --max-time 2 "http://127.0.0.1:$(metrics_port "$1")/metrics" |
    awk '/^mirage_requests_total\{method="\/mirage.v1.Planner\/Plan".*code="OK"/ { n += $2 } END { print n + 0 }'
}
container() { echo "${PROJECT}_$1_1"; }

phase_start "compose: 3 servers healthy"
"${COMPOSE[@]}" down -v >/dev/null 2>&1 || true
STACK_UP=1
"${COMPOSE[@]}" up -d --no-build server-1 server-2 server-3 >"$OUT/compose-up.log" 2>&1 ||
  { tail -30 "$OUT/compose-up.log" >&2; die "podman-compose up (servers)"; }
# Compose healthchecks do not run on a schedule here (no systemd): run the check ourselves.
for i in 1 2 3; do
  healthy=0
  for _ in $(seq 60); do
    if podman healthcheck run "$(container "server-$i")" >/dev/null 2>&1; then healthy=1; break; fi
    sleep 0.5
  done
  [ "$healthy" -eq 1 ] && ok "server-$i healthy (grpc.health.v1 via mirage health)" ||
    die "server-$i not healthy: $(podman logs "$(container "server-$i")" 2>&1 | tail -5)"
done
for i in 1 2 3; do
  ports="$(podman port "$(container "server-$i")")"
  if echo "$ports" | grep -v '127\.0\.0\.1' >/dev/null; then fail "server-$i publishes beyond 127.0.0.1: $ports"; fi
  code="$(curl -s -o /dev/null -w '%{http_code}' --max-time 2 "http://127.0.0.1:$(metrics_port "$i")/healthz" || true)"
  [ "$code" = 200 ] && ok "server-$i /healthz 200 on its 127.0.0.1 port" || fail "server-$i /healthz: $code"
done
phase_end

phase_start "compose: drive, 1 of 3 killed"
"${COMPOSE[@]}" up -d --no-build bridge >>"$OUT/compose-up.log" 2>&1 ||
  { tail -30 "$OUT/compose-up.log" >&2; die "podman-compose up bridge"; }
BRIDGE="$(container bridge)"
for _ in $(seq 100); do
  podman logs "$BRIDGE" 2>&1 | grep "driving the simulated robot" >/dev/null && break
  sleep 0.1
done
sleep 4  # about a third of world 1's drive, in real time
before=()
for i in 1 2 3; do before[i]="$(plan_count "$i")"; done
echo "Plan requests per replica after 4 s: ${before[1]} ${before[2]} ${before[3]}; killing server-2"
podman kill --signal KILL "$(container server-2)" >/dev/null
KILLED_AT=$(date +%s)
if [ "${before[1]}" -gt 0 ] && [ "${before[2]}" -gt 0 ] && [ "${before[3]}" -gt 0 ]; then
  ok "round-robin: every replica answered Plan requests (${before[1]}, ${before[2]}, ${before[3]})"
else
  fail "not every replica answered: ${before[*]}"
fi
rc="$(timeout 120 podman wait "$BRIDGE" || echo timeout)"
podman logs "$BRIDGE" >"$OUT/bridge.log" 2>&1 || true
outcome="$(grep -E "reached the goal|collided|timed out" "$OUT/bridge.log" | head -1 || true)"
echo "bridge: exit $rc, $(( $(date +%s) - KILLED_AT )) s after the kill"
sed -n '/BARN time/,/round trip/p' "$OUT/bridge.log" | sed 's/^/  /'
[ "$rc" = 0 ] && [[ "$outcome" == *"reached the goal"* ]] &&
  ok "the robot reached the goal with server-2 killed during the drive: $outcome" ||
  fail "bridge exit $rc: ${outcome:-no outcome} (see $OUT/bridge.log)"
after1="$(plan_count 1)"; after3="$(plan_count 3)"
[ "$after1" -gt "${before[1]}" ] && [ "$after3" -gt "${before[3]}" ] &&
  ok "server-1 and server-3 took the rest ($((after1 - before[1])) and $((after3 - before[3])) more)" ||
  fail "the surviving replicas did not take over (server-1 $after1, server-3 $after3)"
grep -E "safety stop|resumed" "$OUT/bridge.log" | head -4 | sed 's/^/  /' || true
# SIGTERM as PID 1 of its container: the server drains and exits 0 (compose stop, k8s).
podman stop -t 10 "$(container server-1)" >/dev/null
code="$(podman inspect --format '{{.State.ExitCode}}' "$(container server-1)")"
[ "$code" = 0 ] && ok "server-1 drained on SIGTERM and exited 0" || fail "server-1 exited $code on SIGTERM"
# The run's trajectory, from the bridge's volume; its picture drawn from it by the CLI of the
# server image (the bridge image draws none), into the same volume.
vol="$(podman volume inspect --format '{{.Mountpoint}}' "${PROJECT}_bridge-out" 2>/dev/null || true)"
if [ -n "$vol" ] && [ -s "$vol/bridge.csv" ] && head -1 "$vol/bridge.csv" | grep -q '^t,x,y,yaw$'; then
  cp "$vol/bridge.csv" "$OUT/"
  ok "trajectory written by the non-root bridge ($OUT/bridge.csv)"
else
  fail "no trajectory in the bridge-out volume"
fi
world_file="$(printf 'world_%03d.txt' "$((10#$MIRAGE_WORLD))")"
if podman run --rm --no-healthcheck --read-only --entrypoint mirage -e XDG_CACHE_HOME=/tmp \
  --tmpfs /tmp -v "${PROJECT}_bridge-out:/out" -v "$MIRAGE_BARN_DIR:/data/barn:ro" "$SERVER_IMAGE" \
  render --trajectory /out/bridge.csv --world "/data/barn/worlds/$world_file" --label bridge \
  -o /out/bridge.png >"$OUT/render.log" 2>&1 && [ -n "$vol" ] &&
  head -c 8 "$vol/bridge.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a"; then
  cp "$vol/bridge.png" "$OUT/"
  ok "picture drawn from the trajectory by mirage render in $SERVER_IMAGE ($OUT/bridge.png): $(cat "$OUT/render.log")"
else
  cat "$OUT/render.log" >&2
  fail "mirage render --trajectory (server image) did not draw the run"
fi
phase_end

# --- 7. the Kubernetes manifests under podman kube play ------------------------------------
# deploy/k8s (rendered with kustomize) played as pods: three server replicas with their probes
# answered, the example bridge Job driving through them by the headless Service's name; what
# kube play cannot run is listed in kube_play_test.sh's header and docs/containers.md.
phase_start "kube play (kube_play_test.sh)"
if tests/containers/kube_play_test.sh "$SERVER_IMAGE" "$BARN_IMAGE" >"$OUT/kube-play.log" 2>&1; then
  ok "$(tail -1 "$OUT/kube-play.log")"
else
  tail -30 "$OUT/kube-play.log" >&2
  fail "kube_play_test.sh (see $OUT/kube-play.log)"
fi
phase_end
