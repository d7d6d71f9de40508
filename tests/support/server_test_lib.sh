# Sourced by the shell tests that talk to a real `mirage-server` from Debian's /usr/bin/python3:
# a work folder removed at exit (with the server stopped), fail, and start_server.
# -E: no PYTHONPATH or other PYTHON* settings, -s: no user site packages (Debian packages
# only), -B: no __pycache__ in the source tree.
PYTHON=(/usr/bin/python3 -E -s -B)
WORK="$(mktemp -d)"
cleanup() {
  if [ -n "${PID:-}" ]; then
    kill "$PID" 2>/dev/null || true
    wait "$PID" 2>/dev/null || true
  fi
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# start_server SERVER MODELS: the server on 127.0.0.1 port 0; sets PID, PORT (read from its
# "... listening on HOST:PORT" first line) and FIRST (that line). Fails the test if it does not
# start within 10 s.
start_server() {
  "$1" --address 127.0.0.1:0 --models "$2" > "$WORK/server.out" 2> "$WORK/server.err" &
  PID=$!
  for _ in $(seq 1 100); do
    [ -s "$WORK/server.out" ] && break
    kill -0 "$PID" 2>/dev/null || break
    sleep 0.1
  done
  FIRST="$(head -n 1 "$WORK/server.out")"
  PORT="$(sed -n '1s/.* listening on [^ ]*:\([0-9][0-9]*\)$/\1/p' "$WORK/server.out")"
  [ -n "$PORT" ] || fail "server did not start: $(cat "$WORK/server.out" "$WORK/server.err")"
}
