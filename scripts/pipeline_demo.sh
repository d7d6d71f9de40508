#!/usr/bin/env bash
# The learning pipeline at a small scale: install what is missing, build, collect both
# exploration data sets, hallucinate training samples with both techniques, and draw pictures
# of the hallucinations.
# Usage: scripts/pipeline_demo.sh [seconds of exploration per data set, default 120]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_SET="${1:-120}"
OUT="out/pipeline_demo"

scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target mirage
MIRAGE="build/release/client/mirage"

mkdir -p "$OUT"
for d in d0.4 d1.0; do
  "$MIRAGE" collect --dataset "$d" --duration "$SECONDS_PER_SET" --seed 1 --out "$OUT/$d.run"
  "$MIRAGE" hallucinate --run "$OUT/$d.run" -t most-constrained --out "$OUT/$d.lfh.samples"
  "$MIRAGE" hallucinate --run "$OUT/$d.run" -t minimal --out "$OUT/$d.hlsd.samples"
  for record in 500 1500 2500; do
    "$MIRAGE" render --run "$OUT/$d.run" --sample "$record" --out "$OUT/$d.record$record.png"
  done
done
"$MIRAGE" inspect "$OUT/d1.0.hlsd.samples"
echo
echo "Done. Data sets and training samples are in $OUT/; pictures of the hallucinations:"
ls -1 "$OUT"/*.png | sed 's/^/  /'
