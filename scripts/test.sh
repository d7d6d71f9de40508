#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors, runs every test, then
# the container test: the images built with podman, the compose stack driven through a BARN
# world with a replica killed (tests/containers/containers_test.sh). The image build reuses
# this build's ccache (the ci preset's), so CI compiles each file once.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
ctest --preset ci
tests/containers/containers_test.sh --host-build build/ci
