#!/usr/bin/env bash
# The planning service's speed goals, measured with `mirage bench` against a local
# `mirage-server` on this machine (the load generator shares its cores with the server):
#   unary hlsd-1.0 Plan, one client: p50 <= 150 us
#   saturation (PlanStream sessions or many unary clients): >= 20,000 Plan/s, p99 bounded
# Also the other policies' unary latency, the cost of the metrics interceptor, and the server's
# CPU per request and peak memory. Prints a markdown table; exits 1 if a goal is missed.
# Usage: bench/service_bench.sh [build dir, default build/release] [seconds per run, default 5]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build/release}"
SECONDS_PER_RUN="${2:-5}"
WORK="$(mktemp -d)"
SERVER_PID=""
cleanup() {
  if [ -n "$SERVER_PID" ]; then kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
TICKS=$(getconf CLK_TCK)

start_server() {  # start_server [config file]
  local args=(--address 127.0.0.1:0 --models models --log-level warn)
  if [ -n "${1:-}" ]; then args+=(--config "$1"); fi
  "$BUILD/server/mirage-server" "${args[@]}" >"$WORK/server.out" 2>"$WORK/server.err" &
  SERVER_PID=$!
  for _ in $(seq 100); do
    if grep -q "listening on" "$WORK/server.out" 2>/dev/null; then break; fi
    sleep 0.05
  done
  PORT=$(head -1 "$WORK/server.out" | sed 's/.*://')
  [ -n "$PORT" ] || { cat "$WORK/server.err" >&2; echo "server did not start" >&2; exit 1; }
}

stop_server() {
  kill -TERM "$SERVER_PID"
  wait "$SERVER_PID" || true
  SERVER_PID=""
}

server_cpu_ticks() { awk '{print $14 + $15}' "/proc/$SERVER_PID/stat"; }

missed=0
echo "| run | QPS | p50 | p90 | p99 | max | server CPU per request | goal |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
run() {  # run "label" "goal" bench args...
  local label="$1" goal="$2"; shift 2
  local before after
  before=$(server_cpu_ticks)
  "$BUILD/client/mirage" bench -s "127.0.0.1:$PORT" -d "$SECONDS_PER_RUN" --json "$@" >"$WORK/run.json"
  after=$(server_cpu_ticks)
  python3 - "$WORK/run.json" "$label" "$goal" "$((after - before))" "$TICKS" <<'PY' || missed=1
import json, sys
r = json.load(open(sys.argv[1]))
label, goal, ticks, hz = sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
cpu_us = ticks / hz * 1e6 / max(r["ok"], 1)
met = ""
ok = True
if goal.startswith("p50<="):
    ok = r["p50_us"] <= float(goal[5:]); met = f"p50 <= {goal[5:]} us"
elif goal.startswith("qps>="):
    ok = r["qps"] >= float(goal[5:]); met = f">= {float(goal[5:]) / 1000:g} k/s"
if met:
    met += " (met)" if ok else " (**missed**)"
if r["codes"] != {"OK": r["count"]}:
    ok = False; met += f" errors: {r['codes']}"
print(f"| {label} | {r['qps'] / 1000:.1f} k | {r['p50_us']:.0f} us | {r['p90_us']:.0f} us | "
      f"{r['p99_us']:.0f} us | {r['max_us'] / 1000:.1f} ms | {cpu_us:.0f} us | {met} |")
sys.exit(0 if ok else 1)
PY
}

start_server
run "unary hlsd-1.0, 1 client" "p50<=150" -p hlsd-1.0 -c 1
run "unary hlsd-1.0-safety, 1 client" "" -p hlsd-1.0-safety -c 1
run "unary lfh-1.0, 1 client" "" -p lfh-1.0 -c 1
run "unary dwa, 1 client" "" -p dwa -c 1
run "unary hlsd-1.0, 16 clients on 4 connections" "" -p hlsd-1.0 -c 16 --connections 4
run "PlanStream hlsd-1.0, 4 sessions on 4 connections" "" -p hlsd-1.0 -c 4 --connections 4 --stream
run "PlanStream hlsd-1.0, 16 sessions on 4 connections" "qps>=20000" -p hlsd-1.0 -c 16 --connections 4 --stream
run "PlanStream hlsd-1.0, 64 sessions on 8 connections" "qps>=20000" -p hlsd-1.0 -c 64 --connections 8 --stream
peak_kib=$(awk '/VmHWM/ {print $2}' "/proc/$SERVER_PID/status")
stop_server

printf 'metrics { address: "127.0.0.1:0" }\n' >"$WORK/metrics.textproto"
start_server "$WORK/metrics.textproto"
run "PlanStream hlsd-1.0, 16 sessions, metrics on" "" -p hlsd-1.0 -c 16 --connections 4 --stream
stop_server

echo
echo "server peak memory (VmHWM) after the runs without metrics: $((peak_kib / 1024)) MiB"
lscpu | grep -E "Model name|^CPU\(s\)" || true
if [ "$missed" -ne 0 ]; then echo "a goal was missed" >&2; exit 1; fi
