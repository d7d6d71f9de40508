#!/usr/bin/env bash
# End-to-end: `mirage hallucinate --server` against a real `mirage-server` on port 0: the
# server's answer drawn to PNG and SVG, and bad requests refused with the field named.
# Usage: hallucinate_online_test.sh MIRAGE MIRAGE_SERVER MODELS_DIR
set -euo pipefail
MIRAGE="$1"
SERVER="$2"
MODELS="$3"
WORK="$(mktemp -d)"
cleanup() {
  [ -n "${PID:-}" ] && kill "$PID" 2>/dev/null && wait "$PID" 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$SERVER" --address 127.0.0.1:0 --models "$MODELS" > "$WORK/server.out" 2>&1 &
PID=$!
for _ in $(seq 1 100); do
  grep -q "listening on" "$WORK/server.out" && break
  sleep 0.1
done
PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$WORK/server.out")"
[ -n "$PORT" ] || fail "server did not start: $(cat "$WORK/server.out")"
ADDR="127.0.0.1:$PORT"

"$MIRAGE" hallucinate --help | grep -- "--server" >/dev/null || fail "--help does not document --server"
"$MIRAGE" collect --dataset d1.0 --duration 20 --seed 5 --out "$WORK/d1.run" > /dev/null

# Both techniques side by side (the default with --server), to PNG and SVG.
"$MIRAGE" hallucinate --server "$ADDR" --run "$WORK/d1.run" --record 120 --out "$WORK/both.png" \
  > "$WORK/png.txt" || fail "hallucinate --server to PNG failed"
grep -q "2 panels" "$WORK/png.txt" || fail "PNG: $(cat "$WORK/png.txt")"
head -c 8 "$WORK/both.png" | od -An -tx1 | grep "89 50 4e 47 0d 0a 1a 0a" >/dev/null || fail "not a PNG"
[ "$(stat -c %s "$WORK/both.png")" -gt 20000 ] || fail "the PNG is suspiciously small"
"$MIRAGE" hallucinate --server "$ADDR" --run "$WORK/d1.run" --record 300 -t minimal --scans 5 \
  --seed 9 --out "$WORK/minimal.svg" > "$WORK/svg.txt" || fail "hallucinate --server to SVG failed"
grep -q "1 panel" "$WORK/svg.txt" || fail "SVG: $(cat "$WORK/svg.txt")"
/usr/bin/python3 - "$WORK/minimal.svg" <<'PY' || fail "not a valid SVG"
import sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
assert root.tag.endswith("svg"), root.tag
assert len(list(root.iter())) > 100, "too few elements for a drawn hallucination"
PY

# A record too close to the end of the run: the server names the trajectory; exit 2, no file.
if "$MIRAGE" hallucinate --server "$ADDR" --run "$WORK/d1.run" --record 1000 \
  --out "$WORK/never.png" 2> "$WORK/short.err"; then
  fail "a record without a full horizon was accepted"
fi
grep -q "trajectory" "$WORK/short.err" || fail "short: $(cat "$WORK/short.err")"
grep -q "$ADDR" "$WORK/short.err" || fail "the error does not name the server"
[ -e "$WORK/never.png" ] && fail "a picture was written on error"
# Options that only make sense offline are refused with --server.
if "$MIRAGE" hallucinate --server "$ADDR" --run "$WORK/d1.run" --threads 2 \
  --out "$WORK/never.png" 2> /dev/null; then
  fail "--threads with --server was accepted"
fi
# No server there: exit 1 naming it.
if "$MIRAGE" hallucinate --server 127.0.0.1:1 --timeout 1 --run "$WORK/d1.run" \
  --out "$WORK/never.png" 2> "$WORK/none.err"; then
  fail "hallucinate against no server succeeded"
fi
grep -q "127.0.0.1:1" "$WORK/none.err" || fail "no server: $(cat "$WORK/none.err")"

kill -TERM "$PID"
wait "$PID" || fail "server exited with $? after SIGTERM"
PID=""
echo "PASS"
