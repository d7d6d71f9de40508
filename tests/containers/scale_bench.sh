#!/usr/bin/env bash
# Scale-out figure on one machine: `mirage bench` throughput against 1 and against 2
# mirage-server containers, unary Plan, for hlsd-1.0 and lfh-1.0. The load generator is the
# image's own `mirage bench`, in a container on the host network, one per replica, all at once
# (the total is their sum); then one load generator whose one target resolves to both replicas
# (round_robin). Needs the images of containers_test.sh (localhost/mirage-server).
# Usage: tests/containers/scale_bench.sh [SECONDS]   (default 5 per run)
# On a 2-core machine server and load generator share the cores: the figure shows where one
# box stops, not how machines scale (docs/containers.md, "Scaling out across machines").
set -euo pipefail
cd "$(dirname "$0")/../.."
export CONTAINERS_CONF="$PWD/tests/containers/containers.conf"
SECONDS_PER_RUN="${1:-5}"
IMAGE=localhost/mirage-server:latest
PORTS=(51101 51102)
NAMES=()
cleanup() { [ ${#NAMES[@]} -eq 0 ] || podman rm -f "${NAMES[@]}" >/dev/null 2>&1 || true; }
trap cleanup EXIT
for i in 0 1; do
  NAMES+=("mirage-scale-$i")
  podman rm -f "mirage-scale-$i" >/dev/null 2>&1 || true
  podman run -d --no-healthcheck --name "mirage-scale-$i" -p "127.0.0.1:${PORTS[i]}:50051" "$IMAGE" >/dev/null
done
for i in 0 1; do
  for _ in $(seq 50); do
    podman exec "mirage-scale-$i" mirage health -s 127.0.0.1:50051 >/dev/null 2>&1 && break
    sleep 0.2
  done
done
bench() {  # TARGET POLICY WORKERS CONNECTIONS -> "QPS P50_US P99_US"
  podman run --rm --no-healthcheck --network host --entrypoint mirage "$IMAGE" bench \
    -s "$1" -p "$2" -c "$3" --connections "$4" -d "$SECONDS_PER_RUN" |
    awk '/Requests\/sec/ { q = $2 } /50.0 % in/ { p50 = $4 } /99.0 % in/ { p99 = $4 }
         END { printf "%s %s %s\n", q, p50, p99 }'
}
echo "mirage bench, unary Plan, ${SECONDS_PER_RUN} s per run, $(nproc) cores"
printf '%-9s %-9s %-24s %9s %10s %10s\n' policy replicas load QPS "p50 us" "p99 us"
for policy in hlsd-1.0 lfh-1.0; do
  read -r q p50 p99 < <(bench "127.0.0.1:${PORTS[0]}" "$policy" 8 4)
  printf '%-9s %-9s %-24s %9.0f %10s %10s\n' "$policy" 1 "8 workers, 4 connections" "$q" "$p50" "$p99"
  bench "127.0.0.1:${PORTS[0]}" "$policy" 4 2 >"/tmp/mirage-scale-a.$$" &
  bench "127.0.0.1:${PORTS[1]}" "$policy" 4 2 >"/tmp/mirage-scale-b.$$"
  wait
  read -r qa p50a p99a <"/tmp/mirage-scale-a.$$"
  read -r qb p50b p99b <"/tmp/mirage-scale-b.$$"
  rm -f "/tmp/mirage-scale-a.$$" "/tmp/mirage-scale-b.$$"
  printf '%-9s %-9s %-24s %9.0f %10s %10s\n' "$policy" 2 "2 x (4 workers, 2 conn.)" \
    "$(awk -v a="$qa" -v b="$qb" 'BEGIN { print a + b }')" "$p50a/$p50b" "$p99a/$p99b"
  # One client, one target that resolves to both replicas: gRPC round_robin spreads the calls
  # (what a headless Service's DNS name gives a client in Kubernetes).
  read -r q p50 p99 < <(bench "ipv4:127.0.0.1:${PORTS[0]},127.0.0.1:${PORTS[1]}" "$policy" 8 4)
  printf '%-9s %-9s %-24s %9.0f %10s %10s
' "$policy" 2 "8 workers, round_robin" "$q" "$p50" "$p99"
done
