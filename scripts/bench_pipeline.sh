#!/usr/bin/env bash
# Times the learning pipeline's data stage at full size on this machine: collect both data sets
# (600 s each at 50 Hz) and hallucinate each with both techniques on all cores.
# Usage: scripts/bench_pipeline.sh [build dir] (default build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build/release}"
MIRAGE="$BUILD/client/mirage"
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
start=$(date +%s.%N)
for d in d0.4 d1.0; do
  "$MIRAGE" collect --dataset "$d" --seed 1 --out "$OUT/$d.run"
  for t in most-constrained minimal; do
    "$MIRAGE" hallucinate --run "$OUT/$d.run" -t "$t" --seed 1 --out "$OUT/$d.$t.samples"
  done
done
end=$(date +%s.%N)
du -sh "$OUT"
printf 'pipeline (collect + hallucinate, 2 data sets x 2 techniques): %.1f s on %d cores\n' \
  "$(echo "$end - $start" | bc)" "$(nproc)"
