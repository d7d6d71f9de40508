#!/usr/bin/env bash
# The planning service's speed goals, measured with `mirage bench` against a local
# `mirage-server` on this machine (the load generator shares its cores with the server):
#   unary hlsd-1.0 Plan, one client: p50 <= 150 us
#   saturation (PlanStream sessions or many unary clients): >= 20,000 Plan/s, p99 bounded
# Also the other policies' unary latency, the cost of the metrics interceptor, and the server's
# CPU per request and peak memory. Prints a markdown table; exits 1 if a goal is missed.
# The floor beside the figure: before each Plan run, unless the same server already had it, the
# same `mirage bench` sends the standard grpc.health.v1.Health/Check (`--rpc check`, unary, to the
# whole server) at the same concurrency and connections; a second table gives each Plan run's
# QPS, p50 and p99 beside the Check's and as a ratio to it (a PlanStream run against unary
# Checks: Health has no request-response stream), so the service's overhead reads against
# gRPC's own on this machine. A Check run with any failure also exits 1.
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
SERVER_TAG=0  # which server the Check runs were measured on
: >"$WORK/pairs.tsv"
echo "| run | QPS | p50 | p90 | p99 | max | server CPU per request | goal |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
bench() {  # bench out.json bench args...
  local out="$1"; shift
  # A run with failed requests exits 1: its JSON tells which; the table's checks report it.
  "$BUILD/client/mirage" bench -s "127.0.0.1:$PORT" -d "$SECONDS_PER_RUN" --json "$@" >"$out" ||
    true
}
check_floor() {  # check_floor clients connections: the Check run at that load on this server
  local json="$WORK/check-$SERVER_TAG-$1-$2.json"
  if [ ! -s "$json" ]; then
    bench "$json" --rpc check -c "$1" --connections "$2"
    python3 - "$json" <<'PY' || missed=1
import json, sys
r = json.load(open(sys.argv[1]))
if not (r["ok"] > 0 and r["codes"] == {"OK": r["count"]}):
    sys.exit(f"health Check run failed: {r}")
PY
  fi
  CHECK_JSON="$json"
}
run() {  # run "label" "goal" clients connections bench args...
  local label="$1" goal="$2" clients="$3" connections="$4"; shift 4
  local before after json="$WORK/plan-$(wc -l <"$WORK/pairs.tsv").json"
  check_floor "$clients" "$connections"
  before=$(server_cpu_ticks)
  bench "$json" -c "$clients" --connections "$connections" "$@"
  after=$(server_cpu_ticks)
  printf '%s\t%s\t%s\n' "$label" "$json" "$CHECK_JSON" >>"$WORK/pairs.tsv"
  python3 - "$json" "$label" "$goal" "$((after - before))" "$TICKS" <<'PY' || missed=1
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
run "unary hlsd-1.0, 1 client" "p50<=150" 1 1 -p hlsd-1.0
run "unary hlsd-1.0-safety, 1 client" "" 1 1 -p hlsd-1.0-safety
run "unary lfh-1.0, 1 client" "" 1 1 -p lfh-1.0
run "unary dwa, 1 client" "" 1 1 -p dwa
run "unary hlsd-1.0, 16 clients on 4 connections" "" 16 4 -p hlsd-1.0
run "PlanStream hlsd-1.0, 4 sessions on 4 connections" "" 4 4 -p hlsd-1.0 --stream
run "PlanStream hlsd-1.0, 16 sessions on 4 connections" "qps>=20000" 16 4 -p hlsd-1.0 --stream
run "PlanStream hlsd-1.0, 64 sessions on 8 connections" "qps>=20000" 64 8 -p hlsd-1.0 --stream
peak_kib=$(awk '/VmHWM/ {print $2}' "/proc/$SERVER_PID/status")
stop_server

printf 'metrics { address: "127.0.0.1:0" }\n' >"$WORK/metrics.textproto"
start_server "$WORK/metrics.textproto"
SERVER_TAG=1
run "PlanStream hlsd-1.0, 16 sessions, metrics on" "" 16 4 -p hlsd-1.0 --stream
stop_server

echo
echo "Against the floor: each Plan run beside unary grpc.health.v1.Health/Check at the same"
echo "clients and connections on the same server (ratio = Plan / Check)."
echo
python3 - "$WORK/pairs.tsv" <<'PY' || missed=1
import json, sys
print("| run | QPS (Plan / Check) | ratio | p50 (Plan / Check) | ratio | p99 (Plan / Check) "
      "| ratio |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for line in open(sys.argv[1]):
    label, plan_path, check_path = line.rstrip("\n").split("\t")
    try:
        p, c = json.load(open(plan_path)), json.load(open(check_path))
    except (OSError, ValueError):
        print(f"| {label} | no figures: a run failed | | | | | |")
        continue
    def ratio(key):
        return f"{p[key] / c[key]:.2f}x" if c[key] > 0 else "n/a"
    print(f"| {label} | {p['qps'] / 1000:.1f} k / {c['qps'] / 1000:.1f} k | {ratio('qps')} | "
          f"{p['p50_us']:.0f} / {c['p50_us']:.0f} us | {ratio('p50_us')} | "
          f"{p['p99_us']:.0f} / {c['p99_us']:.0f} us | {ratio('p99_us')} |")
PY
echo
echo "server peak memory (VmHWM) after the runs without metrics: $((peak_kib / 1024)) MiB"
lscpu | grep -E "Model name|^CPU\(s\)" || true
if [ "$missed" -ne 0 ]; then echo "a goal was missed" >&2; exit 1; fi
