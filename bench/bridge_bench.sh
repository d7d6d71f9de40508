#!/usr/bin/env bash
# The robot bridge's cycle cost: mirage-bridge drives the simulated robot (as fast as the server
# answers) through BARN worlds via a local mirage-server, unary and PlanStream, and reports the
# control cycles per second of the whole loop (simulator, navigation, request, limits) and the
# request round trip p50/p99 from the bridge's own summary. At 20 Hz a cycle has 50 ms and the
# request's deadline is 40 ms; the goal is a p99 round trip well inside it.
# Usage: bench/bridge_bench.sh [build dir, default build/release] [worlds, default "1 50 100 151 200"]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build/release}"
WORLDS="${2:-1 50 100 151 200}"
WORK="$(mktemp -d)"
PID=""
trap '[ -n "$PID" ] && kill "$PID" 2>/dev/null; rm -rf "$WORK"' EXIT
"$BUILD/server/mirage-server" --address 127.0.0.1:0 --models models --log-level warn \
  > "$WORK/server.out" 2>&1 &
PID=$!
for _ in $(seq 100); do grep -q "listening on" "$WORK/server.out" && break; sleep 0.05; done
PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$WORK/server.out")"
echo "| policy | mode | worlds | cycles | cycles/s | request p50 | request p99 | outcomes |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
for policy in lfh-1.0 hlsd-1.0; do
  for mode in unary stream; do
    flag=""; [ "$mode" = stream ] && flag="--stream"
    cycles=0; ok=0; total=0; p50s=(); p99s=()
    start=$(date +%s.%N)
    for w in $WORLDS; do
      out="$("$BUILD/robot_bridge/mirage-bridge" --world "$w" -p "$policy" $flag -s "127.0.0.1:$PORT" \
        --log-level warn || true)"
      total=$((total + 1))
      echo "$out" | grep "reached the goal" >/dev/null && ok=$((ok + 1))
      c=$(echo "$out" | sed -n 's/.* \([0-9]*\) cycles,.*/\1/p')
      cycles=$((cycles + c))
      p50s+=("$(echo "$out" | sed -n 's/.*requests: p50 \([0-9.]*\) ms.*/\1/p')")
      p99s+=("$(echo "$out" | sed -n 's/.*p99 \([0-9.]*\) ms round trip.*/\1/p')")
    done
    end=$(date +%s.%N)
    median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
    worst() { printf '%s\n' "$@" | sort -g | tail -1; }
    printf '| %s | %s | %d | %d | %.0f | %s ms (median of runs) | %s ms (worst run) | %d/%d reached |\n' \
      "$policy" "$mode" "$total" "$cycles" "$(echo "$cycles / ($end - $start)" | bc -l)" \
      "$(median "${p50s[@]}")" "$(worst "${p99s[@]}")" "$ok" "$total"
  done
done
