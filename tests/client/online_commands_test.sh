#!/usr/bin/env bash
# End-to-end: the real `mirage` CLI against a real `mirage-server` on port 0.
# Usage: online_commands_test.sh MIRAGE MIRAGE_SERVER MODELS_DIR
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

# policies: every shipped model (HLSD also with its safety layer) and DWA.
"$MIRAGE" policies --server "127.0.0.1:$PORT" > "$WORK/policies.txt"
for p in dwa hlsd-0.4 hlsd-0.4-safety hlsd-1.0 hlsd-1.0-safety lfh-0.4 lfh-1.0; do
  grep -q "^$p " "$WORK/policies.txt" || fail "policies does not list $p: $(cat "$WORK/policies.txt")"
done
grep -q "crc" "$WORK/policies.txt" || fail "policies shows no model versions"
# A gRPC target with several addresses (as a headless Service's DNS name resolves), under both
# load-balancing policies; an unknown policy is refused before anything is sent.
for lb in round_robin pick_first; do
  "$MIRAGE" policies --server "ipv4:127.0.0.1:$PORT,127.0.0.1:$PORT" --load-balancing "$lb" \
    > "$WORK/policies-$lb.txt" || fail "policies --load-balancing $lb"
  cmp -s "$WORK/policies.txt" "$WORK/policies-$lb.txt" || fail "policies differ under $lb"
done
if "$MIRAGE" policies --server "127.0.0.1:$PORT" --load-balancing grpclb 2> "$WORK/err.txt"; then
  fail "--load-balancing grpclb was accepted"
fi
grep -q "round_robin" "$WORK/err.txt" || fail "--load-balancing error: $(cat "$WORK/err.txt")"

# health: the server and each policy SERVING; an unknown policy is not (exit 1).
[ "$("$MIRAGE" health --server "127.0.0.1:$PORT")" = "SERVING" ] || fail "server not SERVING"
[ "$("$MIRAGE" health --server "127.0.0.1:$PORT" --policy hlsd-1.0)" = "hlsd-1.0: SERVING" ] ||
  fail "hlsd-1.0 not SERVING"
if "$MIRAGE" health --server "127.0.0.1:$PORT" --policy no-such 2> "$WORK/h.txt"; then
  fail "health of an unknown policy succeeded"
fi
grep -qi "not.found\|unknown" "$WORK/h.txt" || fail "unknown policy: $(cat "$WORK/h.txt")"

# plan: an open field with the goal to the left turns left; a wall ahead (every beam 0.3 m)
# with the safety layer is not a plain follow; JSON parses; bad input is refused.
"$MIRAGE" plan --server "127.0.0.1:$PORT" --policy hlsd-1.0 --open --goal 0,3 --json \
  > "$WORK/plan.json"
/usr/bin/python3 - "$WORK/plan.json" <<'PY' || fail "plan JSON: $(cat "$WORK/plan.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["w"] > 0.2, r
assert r["mode"] == "follow", r
assert "crc" in r["model_version"], r
PY
python3 -c 'print("\n".join(["0.3"] * 720))' > "$WORK/wall.txt"
"$MIRAGE" plan --server "127.0.0.1:$PORT" --policy hlsd-1.0-safety --scan "$WORK/wall.txt" \
  --goal 3,0 --velocity 0.8,0 > "$WORK/wall.out" || fail "plan with a wall failed"
grep -q "mode \(slow_down\|recovery\)" "$WORK/wall.out" || fail "wall: $(cat "$WORK/wall.out")"
sed '5s/.*/-0.5/' "$WORK/wall.txt" > "$WORK/negative.txt"
if "$MIRAGE" plan --server "127.0.0.1:$PORT" --scan "$WORK/negative.txt" 2> "$WORK/neg.err"; then
  fail "a scan with a negative range was accepted"
fi
grep -q "scan range 4" "$WORK/neg.err" || fail "negative range: $(cat "$WORK/neg.err")"
printf '1.0 2.0 nan-ish\n' > "$WORK/bad.txt"
if "$MIRAGE" plan --server "127.0.0.1:$PORT" --scan "$WORK/bad.txt" 2> "$WORK/bad.err"; then
  fail "a malformed scan file was accepted"
fi
grep -q "bad.txt:1" "$WORK/bad.err" || fail "malformed scan: $(cat "$WORK/bad.err")"

# bench: a count of unary requests and of streamed ones all succeed; failures exit 1.
"$MIRAGE" bench --server "127.0.0.1:$PORT" -p hlsd-1.0 -n 200 -c 2 --json > "$WORK/bench.json" ||
  fail "bench failed: $(cat "$WORK/bench.json")"
"$MIRAGE" bench --server "127.0.0.1:$PORT" -p lfh-0.4 -n 100 -c 2 --stream --json \
  > "$WORK/bench_stream.json" || fail "bench --stream failed: $(cat "$WORK/bench_stream.json")"
/usr/bin/python3 - "$WORK/bench.json" "$WORK/bench_stream.json" <<'PY' || fail "bench JSON"
import json, sys
for path in sys.argv[1:]:
    r = json.load(open(path))
    assert r["ok"] >= 100 and r["codes"] == {"OK": r["ok"]}, r
    assert 0 < r["p50_us"] <= r["p99_us"], r
PY
if "$MIRAGE" bench --server "127.0.0.1:$PORT" -p no-such -n 5 > "$WORK/bench_bad.txt"; then
  fail "bench of an unknown policy exited 0"
fi
grep -q "NOT_FOUND" "$WORK/bench_bad.txt" || fail "bench codes: $(cat "$WORK/bench_bad.txt")"
# bench --rpc check: the health Check (the floor service_bench.sh reads Plan against) through the
# same workers and report, of the whole server on 2 connections and of one policy; an unknown
# policy, a server that is not there and --stream (PlanStream's) all fail.
"$MIRAGE" bench --server "127.0.0.1:$PORT" --rpc check -n 300 -c 4 --connections 2 --json \
  > "$WORK/bench_check.json" || fail "bench --rpc check failed: $(cat "$WORK/bench_check.json")"
"$MIRAGE" bench --server "127.0.0.1:$PORT" --rpc check -p hlsd-1.0 -n 100 --json \
  > "$WORK/bench_check_policy.json" ||
  fail "bench --rpc check -p failed: $(cat "$WORK/bench_check_policy.json")"
/usr/bin/python3 - "$WORK/bench_check.json" "$WORK/bench_check_policy.json" <<'PY' ||
import json, sys
r = json.load(open(sys.argv[1]))
assert r["rpc"] == "check" and r["policy"] == "" and r["mode"] == "unary", r
assert r["concurrency"] == 4 and r["connections"] == 2, r
assert r["count"] == 300 and r["ok"] == 300 and r["codes"] == {"OK": 300}, r
assert 0 < r["p50_us"] <= r["p99_us"] <= r["max_us"] and r["qps"] > 0, r
p = json.load(open(sys.argv[2]))
assert p["rpc"] == "check" and p["policy"] == "hlsd-1.0" and p["codes"] == {"OK": 100}, p
PY
  fail "bench --rpc check JSON: $(cat "$WORK/bench_check.json" "$WORK/bench_check_policy.json")"
"$MIRAGE" bench --server "127.0.0.1:$PORT" --rpc check -n 50 > "$WORK/bench_check.txt" ||
  fail "bench --rpc check (text) failed: $(cat "$WORK/bench_check.txt")"
grep -q "health Check of the server" "$WORK/bench_check.txt" &&
  grep -q "\[OK\]  50 responses" "$WORK/bench_check.txt" ||
  fail "bench --rpc check report: $(cat "$WORK/bench_check.txt")"
set +e
"$MIRAGE" bench --server "127.0.0.1:$PORT" --rpc check -p no-such -n 5 > "$WORK/bench_check_bad.txt"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "bench --rpc check of an unknown policy exited $rc"
grep -q "\[NOT_FOUND\]  5 responses" "$WORK/bench_check_bad.txt" ||
  fail "bench --rpc check codes: $(cat "$WORK/bench_check_bad.txt")"
set +e
"$MIRAGE" bench --server 127.0.0.1:1 --rpc check -n 5 --json > "$WORK/bench_check_none.json"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "bench --rpc check against no server exited $rc"
grep -q '"UNAVAILABLE": 5' "$WORK/bench_check_none.json" ||
  fail "bench --rpc check against no server: $(cat "$WORK/bench_check_none.json")"
if "$MIRAGE" bench --server "127.0.0.1:$PORT" --rpc check --stream -n 5 \
  2> "$WORK/bench_check_stream.err"; then
  fail "bench --rpc check --stream was accepted"
fi
grep -q "unary only" "$WORK/bench_check_stream.err" ||
  fail "bench --rpc check --stream: $(cat "$WORK/bench_check_stream.err")"

# plan from a recorded run: a one-world evaluation's trajectory replayed at t = 3 s through the
# server gives a finite command; a time outside the run is refused.
BARN="${MIRAGE_BARN_DIR:-$MODELS/../data/barn}"
"$MIRAGE" eval -q --no-pictures -p "$MODELS/hlsd-1.0.model" --worlds "$BARN/worlds" \
  --world-list 1 -o "$WORK/eval" > /dev/null || fail "eval of world 1 failed"
TRAJ="$WORK/eval/hlsd-1.0/trajectories/world_001_seed_1.csv"
"$MIRAGE" plan --server "127.0.0.1:$PORT" -p hlsd-1.0 --world "$BARN/worlds/world_001.txt" \
  --trajectory "$TRAJ" --time 3 --json > "$WORK/replay.json" || fail "plan --trajectory failed"
/usr/bin/python3 - "$WORK/replay.json" <<'PY' || fail "plan --trajectory: $(cat "$WORK/replay.json")"
import json, math, sys
r = json.load(open(sys.argv[1]))
assert math.isfinite(r["v"]) and math.isfinite(r["w"]) and r["v"] > 0.1, r
PY
if "$MIRAGE" plan --server "127.0.0.1:$PORT" --world "$BARN/worlds/world_001.txt" \
  --trajectory "$TRAJ" --time 1e6 2> "$WORK/replay.err"; then
  fail "a time outside the run was accepted"
fi
grep -q "outside" "$WORK/replay.err" || fail "time outside: $(cat "$WORK/replay.err")"

# reload: the server reloads its models on request and reports the new generation.
"$MIRAGE" reload --server "127.0.0.1:$PORT" > "$WORK/reload.txt" || fail "reload failed"
grep -q "generation 2, 7 policies" "$WORK/reload.txt" || fail "reload: $(cat "$WORK/reload.txt")"

# A server that is not there: exit 1 with the address in the message, quickly.
if "$MIRAGE" policies --server 127.0.0.1:1 --timeout 1 2> "$WORK/err.txt"; then
  fail "policies against no server succeeded"
fi
grep -q "127.0.0.1:1" "$WORK/err.txt" || fail "error does not name the server: $(cat "$WORK/err.txt")"

# SIGTERM drains and exits 0.
kill -TERM "$PID"
wait "$PID" || fail "server exited with $? after SIGTERM"
PID=""
grep -q "stopped" "$WORK/server.out" || fail "server did not report stopping"
echo "PASS"
