#!/usr/bin/env bash
# Builds the release tree and runs every benchmark: Google Benchmark binaries pinned to one core,
# then the full-size pipeline timing on all cores. Figures go to BENCHMARKS.md by hand.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake --preset release -DMIRAGE_BUILD_TESTS=OFF >/dev/null
cmake --build --preset release
lscpu | grep -E "Model name|^CPU\(s\)" || true
for b in ray_cast_bench hallucination_bench; do
  taskset -c 0 "build/release/bench/$b" --benchmark_min_time=1 "$@"
done
scripts/bench_pipeline.sh build/release
