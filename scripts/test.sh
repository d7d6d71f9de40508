#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors and runs every test; then
# the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (clang, the sanitize
# preset) and each fuzz harness for a bounded time; then the container test: the images built
# with podman, the compose stack driven through a BARN world with a replica killed
# (tests/containers/containers_test.sh). The image build reuses the first build's ccache (the
# ci preset's), so CI compiles each file once per compiler.
# MIRAGE_FUZZ_SECONDS (default 15): each harness's run; 0 skips them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
stage() { printf '\n== %s (%s)\n' "$1" "$(date -u +%H:%M:%S)"; }
stage "release build (gcc, -Werror)"
cmake --preset ci >/dev/null
cmake --build --preset ci
stage "release tests"
ctest --preset ci
stage "sanitized build (clang, ASan + UBSan)"
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize
stage "sanitized tests"
ctest --preset sanitize
if [ "${MIRAGE_FUZZ_SECONDS:-15}" -gt 0 ]; then
  stage "fuzzing, ${MIRAGE_FUZZ_SECONDS:-15} s per harness"
  MIRAGE_FUZZ_SEED="${MIRAGE_FUZZ_SEED:-1}" fuzz/run_fuzzers.sh build/sanitize "${MIRAGE_FUZZ_SECONDS:-15}"
fi
stage "containers"
tests/containers/containers_test.sh --host-build build/ci
stage "done"
