#!/usr/bin/env bash
# The server reads no file a request names: mirage-server runs under strace (every file
# syscall of every thread); once it listens, requests name files in every string field they
# have (the policy, the planner state, a Hallucinate's... none takes a path, so the strings are
# paths and traversals: /etc/passwd, ../models/lfh-1.0.model, the models folder's own files).
# They get NOT_FOUND / INVALID_ARGUMENT, and the trace shows no file opened, stat'ed or read
# after start-up other than a reload's models folder (triggered here by SIGHUP, not a request).
# Usage: no_request_files_test.sh MIRAGE_SERVER MIRAGE SOURCE_DIR
set -euo pipefail
SERVER="$1"; MIRAGE="$2"; SRC="$3"
WORK="$(mktemp -d)"
SERVER_PID=""
cleanup() {  # SERVER_PID is strace's; the server is its child
  if [ -n "$SERVER_PID" ]; then
    pkill -TERM -P "$SERVER_PID" 2>/dev/null || true
    kill "$SERVER_PID" 2>/dev/null || true
    wait "$SERVER_PID" 2>/dev/null || true
  fi
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v strace >/dev/null || fail "strace is not installed (scripts/install_deps.sh installs it)"

strace -f -qq -e trace=%file,%desc -e signal=none -o "$WORK/trace.txt" \
  "$SERVER" --address 127.0.0.1:0 --models "$SRC/models" --log-level warn >"$WORK/server.out" 2>&1 &
SERVER_PID=$!
for _ in $(seq 200); do grep "listening on" "$WORK/server.out" >/dev/null 2>&1 && break; sleep 0.05; done
PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$WORK/server.out")"
[ -n "$PORT" ] || fail "server did not start: $(cat "$WORK/server.out")"
sleep 0.3
MARK=$(wc -l <"$WORK/trace.txt")

names=(/etc/passwd ../models/lfh-1.0.model "$SRC/models/hlsd-1.0.model" "$SRC/models/hlsd-1.0"
       file:///etc/shadow "hlsd-1.0/../../../etc/hosts" "\$(touch $WORK/pwned)")
for n in "${names[@]}"; do
  if "$MIRAGE" plan -s "127.0.0.1:$PORT" --policy "$n" --open >"$WORK/plan.txt" 2>&1; then
    fail "policy '$n' was answered: $(cat "$WORK/plan.txt")"
  fi
  grep "unknown policy" "$WORK/plan.txt" >/dev/null || fail "policy '$n': $(cat "$WORK/plan.txt")"
done
# The planner state is opaque bytes: a path in it is a corrupt state, nothing more.
/usr/bin/python3 - "$PORT" "$SRC" <<'PY' || fail "python client"
import importlib, subprocess, sys, tempfile
import grpc
port, src = sys.argv[1], sys.argv[2]
out = tempfile.mkdtemp()
subprocess.check_call(["protoc", f"-I{src}/proto", f"--python_out={out}",
                       "mirage/v1/planner_service.proto"])
sys.path.insert(0, out)
pb = importlib.import_module("mirage.v1.planner_service_pb2")
channel = grpc.insecure_channel(f"127.0.0.1:{port}")
plan = channel.unary_unary("/mirage.v1.Planner/Plan",
                           request_serializer=pb.PlanRequest.SerializeToString,
                           response_deserializer=pb.PlanResponse.FromString)
for state in [b"/etc/passwd", b"../models/lfh-1.0.model", (src + "/models/lfh-1.0.model").encode()]:
    r = pb.PlanRequest(policy="lfh-1.0", planner_state=state)
    r.scan.angle_min, r.scan.angle_increment = -2.35619449, 2 * 2.35619449 / 719
    r.scan.angle_max = r.scan.angle_min + 719 * r.scan.angle_increment
    r.scan.range_max = 30.0
    r.scan.ranges.extend([3.0] * 720)
    r.goal.robot_frame.x = 3.0
    try:
        plan(r, timeout=5)
        sys.exit(f"a planner_state of {state!r} was accepted")
    except grpc.RpcError as e:
        if e.code() != grpc.StatusCode.INVALID_ARGUMENT:
            sys.exit(f"planner_state {state!r}: {e.code()} {e.details()}")
PY
sleep 0.3
[ ! -e "$WORK/pwned" ] || fail "a policy name was run as a command"
tail -n +"$((MARK + 1))" "$WORK/trace.txt" >"$WORK/after.txt"
# File syscalls after start-up that name a path (open, stat, access, readlink, exec, ...).
grep -E '(open|openat|openat2|stat|lstat|newfstatat|statx|access|faccessat2?|readlink(at)?|execve)\(' \
  "$WORK/after.txt" | grep -o '"[^"]*"' | tr -d '"' | grep . | sort -u >"$WORK/paths.txt" || true
# What a request said must never reach the file system...
for n in passwd shadow hosts lfh-1.0.model hlsd-1.0 pwned models; do
  if grep -F "$n" "$WORK/paths.txt" >/dev/null; then
    fail "a path from a request was touched: $(grep -F "$n" "$WORK/paths.txt")"
  fi
done
# ...and what the runtime reads by itself while serving is system information only (glibc's
# CPU count, abseil's clock, the time zone for log stamps).
other="$(grep -vE '^(/sys/devices/system/cpu/|/proc/self/|/proc/[0-9]+/|/etc/localtime$)' "$WORK/paths.txt" || true)"
[ -z "$other" ] || fail "the server touched files while answering requests:
$other"
echo "while answering, the server touched only: $(tr '\n' ' ' <"$WORK/paths.txt")"
echo "requests naming ${#names[@]} paths as policies and 3 as planner states: refused; no file touched"
# A reload (SIGHUP, the operator's action) does read the models folder: the trace sees it.
model_opens() { grep -cE 'open.*/models/[^"]*\.model"' "$WORK/trace.txt" || true; }
before=$(model_opens)
kill -HUP "$(pgrep -P "$SERVER_PID")"
sleep 1
after=$(model_opens)
[ "$after" -gt "$before" ] ||
  fail "the trace did not see the reload open the models ($before, then $after): not tracing?"
echo "a SIGHUP reload opened $((after - before)) model files, as the trace shows"
echo "PASS"
