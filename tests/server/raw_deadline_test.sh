#!/usr/bin/env bash
# End-to-end: Plan calls sent over raw HTTP/2 with "grpc-timeout: 1u" to a real mirage-server
# on port 0 (tests/server/raw_deadline_probe.py, Debian's python3-hyperframe and python3-hpack)
# are answered DEADLINE_EXCEEDED, never with a command, and the connection then serves a call
# with time to spare.
# Usage: raw_deadline_test.sh MIRAGE_SERVER MODELS_DIR
set -euo pipefail
SERVER="$1"
MODELS="$2"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=../support/server_test_lib.sh
. "$HERE/../support/server_test_lib.sh"

"${PYTHON[@]}" -c 'import hyperframe, hpack, google.protobuf' 2> "$WORK/import.err" ||
  fail "python3-hyperframe / python3-hpack / python3-protobuf missing (scripts/install_deps.sh): $(cat "$WORK/import.err")"
start_server "$SERVER" "$MODELS"
timeout 60 "${PYTHON[@]}" "$HERE/raw_deadline_probe.py" --server "127.0.0.1:$PORT" --count 20 \
  --generated-dir "$WORK/gen" || fail "expired calls were answered otherwise (above)"
kill -0 "$PID" || fail "the server died"
echo "raw_deadline: ok"
