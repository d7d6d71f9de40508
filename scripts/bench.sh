#!/usr/bin/env bash
# Builds the release tree and runs every benchmark: Google Benchmark binaries pinned to one core
# (nn_bench's training steps use both), the full-size pipeline timing, and the training
# throughput against PyTorch (bench/train_throughput.sh), the MuJoCo Jackal's real-time factor
# (physics_bench, when built with MIRAGE_WITH_PHYSICS) and the BARN evaluation's speed
# (bench/eval_speed.sh), and the planning service under load (bench/service_bench.sh). Figures
# go to BENCHMARKS.md by hand.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target mirage mirage-server ray_cast_bench hallucination_bench nn_bench \
  navigation_bench planning_bench metrics_bench
cmake --build --preset release --target ros2_bench 2>/dev/null || echo "ros2_bench: not built"
cmake --build --preset release --target physics_bench 2>/dev/null || echo "physics_bench: not built"
lscpu | grep -E "Model name|^CPU\(s\)" || true
for b in ray_cast_bench hallucination_bench navigation_bench planning_bench metrics_bench \
         physics_bench ros2_bench; do
  [ -x "build/release/bench/$b" ] || continue
  taskset -c 0 "build/release/bench/$b" --benchmark_min_time=1 "$@"
done
taskset -c 0 build/release/bench/nn_bench --benchmark_filter='Inference' --benchmark_min_time=1 \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true "$@"
build/release/bench/nn_bench --benchmark_filter='TrainStep' --benchmark_min_time=1 "$@"
scripts/bench_pipeline.sh build/release
bench/train_throughput.sh
bench/eval_speed.sh build/release
bench/service_bench.sh build/release
