#!/usr/bin/env bash
# Runs every fuzz harness with libFuzzer for a bounded time (the sanitize preset's build:
# clang, ASan + UBSan, coverage). Seeds: mirage-fuzz-seeds (a real bridge drive and the real
# pipeline) plus fuzz/regressions/NAME. New interesting inputs go to out/fuzz/NAME/corpus
# (kept between runs); a finding (crash, sanitizer report, failed property, timeout, leak)
# is written to out/fuzz/NAME/findings/ and fails the run. To keep a finding as a regression
# test once fixed: cp out/fuzz/NAME/findings/crash-* fuzz/regressions/NAME/.
# Usage: fuzz/run_fuzzers.sh [build dir, default build/sanitize] [seconds each, default 60]
#                            [harness names..., default all]
# MIRAGE_FUZZ_SEED: libFuzzer's -seed (CI sets 1, so a run depends on the code, not on luck);
# unset, each run draws its own.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build/sanitize}"
SECONDS_EACH="${2:-60}"
shift 2 2>/dev/null || shift $#
NAMES=("$@")
[ ${#NAMES[@]} -gt 0 ] || NAMES=(plan_request hallucinate_request model_file data_file config)
BARN="${MIRAGE_BARN_DIR:-$PWD/data/barn}"
SEEDS="$BUILD/fuzz/seeds"
"$BUILD/fuzz/mirage-fuzz-seeds" "$SEEDS" "$BARN/worlds/world_001.txt" "$BARN/containment_walls.txt" >/dev/null
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=0
for name in "${NAMES[@]}"; do
  out="out/fuzz/$name"
  mkdir -p "$out/corpus" "$out/findings"
  log="$out/fuzz.log"
  seed=()
  [ -z "${MIRAGE_FUZZ_SEED:-}" ] || seed=(-seed="$MIRAGE_FUZZ_SEED")
  # Cost bounds, each input: a Plan request is planned in 0.5 s under ASan (the harness checks
  # each cycle's time itself; libFuzzer's timeout catches a hang), the others in 10 s; memory
  # within 2 GiB (ASan's shadow and quarantine included).
  timeout_s=10
  [ "$name" != plan_request ] || timeout_s=2
  if "$BUILD/fuzz/${name}_fuzzer" "${seed[@]}" -max_total_time="$SECONDS_EACH" -timeout="$timeout_s" -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$out/findings/" \
      "$out/corpus" "$SEEDS/$name" "fuzz/regressions/$name" >"$log" 2>&1; then
    status=ok
  else
    status=FINDING
    failed=1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  printf 'fuzz: %-8s %-20s %s s, %s runs (%s/s), %s, corpus %s\n' "$status" "$name" \
    "$SECONDS_EACH" "${execs:-?}" "${rate:-?}" "${cov:-?}" "$(ls "$out/corpus" | wc -l)"
  if [ "$status" = FINDING ]; then
    grep -m5 -E "ERROR: |FUZZ_CHECK|SUMMARY|Test unit written" "$log" | sed "s/^/    /" || true
    echo "    the whole log: $log; to rerun a finding: $BUILD/fuzz/${name}_fuzzer $out/findings/FILE"
  fi
done
exit "$failed"
