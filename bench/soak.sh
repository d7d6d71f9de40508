#!/usr/bin/env bash
# Soak test, loopback only: one mirage-server, full-rate PlanStream traffic from many clients
# for a bounded time (`mirage bench --stream`), with model reloads in the middle:
#   at 20%: a corrupt model appears in the models folder and `mirage reload` is refused
#           (FAILED_PRECONDITION: the injected error; the old models keep serving);
#   at 30%: the corrupt file is gone and SIGHUP reloads the good set;
#   at 40%: lfh-0.4.model is removed and `mirage reload` drops that policy.
# The server's resident memory (VmRSS) is sampled every second. Passes when:
#   - every Plan of the load succeeded (no error other than the injected reload refusal),
#   - the refused reload was refused, the others took effect,
#   - memory stays flat: no growth under load after the reloads (the median RSS of the last
#     tenth within 2% or 2 MiB of the median at 50-60%), and the reloads' one-time cost (a
#     second model set is loaded before the first is freed; glibc keeps some of it) under
#     16 MiB (the median at 50-60% against the median at 10-20%, before the reloads).
# Prints the figures (QPS, p50/p99/max, RSS) and "soak: PASS" or "soak: FAIL"; exit 1 on fail.
# Usage: bench/soak.sh [build dir, default build/release] [seconds, default 300]
#                      [workers, default 64] [connections, default 8] [policy, default hlsd-1.0]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build/release}"
SECONDS_TOTAL="${2:-300}"
WORKERS="${3:-64}"
CONNECTIONS="${4:-8}"
POLICY="${5:-hlsd-1.0}"
MIRAGE="$BUILD/client/mirage"
WORK="$(mktemp -d)"
SERVER_PID=""
BENCH_PID=""
cleanup() {
  [ -n "$BENCH_PID" ] && kill "$BENCH_PID" 2>/dev/null || true
  if [ -n "$SERVER_PID" ]; then kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
fail=0
check() {  # check CONDITION-STATUS MESSAGE
  if [ "$1" -eq 0 ]; then echo "soak: ok   $2"; else echo "soak: FAIL $2"; fail=1; fi
}

mkdir -p "$WORK/models"
cp models/*.model "$WORK/models/"
"$BUILD/server/mirage-server" --address 127.0.0.1:0 --models "$WORK/models" --log-level warn \
  >"$WORK/server.out" 2>"$WORK/server.err" &
SERVER_PID=$!
for _ in $(seq 100); do grep "listening on" "$WORK/server.out" >/dev/null 2>&1 && break; sleep 0.05; done
PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$WORK/server.out")"
[ -n "$PORT" ] || { cat "$WORK/server.err" >&2; echo "soak: the server did not start" >&2; exit 1; }
TARGET="127.0.0.1:$PORT"

rss_kib() { awk '/^VmRSS:/ { print $2 }' "/proc/$SERVER_PID/status"; }
"$MIRAGE" bench -s "$TARGET" -p "$POLICY" --stream -c "$WORKERS" --connections "$CONNECTIONS" \
  -d "$SECONDS_TOTAL" --json >"$WORK/bench.json" 2>"$WORK/bench.err" &
BENCH_PID=$!
START=$(date +%s.%N)
elapsed() { awk -v s="$START" -v n="$(date +%s.%N)" 'BEGIN { printf "%d", n - s }'; }
at_corrupt=$((SECONDS_TOTAL / 5)); at_sighup=$((3 * SECONDS_TOTAL / 10)); at_remove=$((2 * SECONDS_TOTAL / 5))
step=0
: >"$WORK/rss.tsv"
while kill -0 "$BENCH_PID" 2>/dev/null; do
  t=$(elapsed)
  echo -e "$t\t$(rss_kib)" >>"$WORK/rss.tsv"
  if [ "$step" -eq 0 ] && [ "$t" -ge "$at_corrupt" ]; then
    head -c 4096 /dev/urandom >"$WORK/models/corrupt.model"
    if "$MIRAGE" reload -s "$TARGET" >"$WORK/reload1.txt" 2>&1; then r=1; else r=0; fi
    check $r "at ${t} s: reload with a corrupt model refused ($(tr '\n' ' ' <"$WORK/reload1.txt" | cut -c1-100))"
    step=1
  elif [ "$step" -eq 1 ] && [ "$t" -ge "$at_sighup" ]; then
    rm -f "$WORK/models/corrupt.model"
    kill -HUP "$SERVER_PID"
    step=2
  elif [ "$step" -eq 2 ] && [ "$t" -ge "$at_remove" ]; then
    rm -f "$WORK/models/lfh-0.4.model"
    if "$MIRAGE" reload -s "$TARGET" >"$WORK/reload3.txt" 2>&1; then r=0; else r=1; fi
    check $r "at ${t} s: reload without lfh-0.4: $(tr '\n' ' ' <"$WORK/reload3.txt" | cut -c1-80)"
    step=3
  fi
  sleep 1
done
wait "$BENCH_PID" && bench_rc=0 || bench_rc=$?
BENCH_PID=""
"$MIRAGE" policies -s "$TARGET" >"$WORK/policies.txt"
if grep "^lfh-0.4 " "$WORK/policies.txt" >/dev/null || ! grep "^lfh-1.0 " "$WORK/policies.txt" >/dev/null
then r=1; else r=0; fi
check $r "after the reloads lfh-0.4 is gone and the rest is served"

read -r count ok qps p50 p99 maxus codes < <(/usr/bin/python3 - "$WORK/bench.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(r["count"], r["ok"], r["qps"], r["p50_us"], r["p99_us"], r["max_us"],
      ",".join(f"{k}={v}" for k, v in sorted(r["codes"].items())))
PY
)
check $(( bench_rc == 0 && count == ok ? 0 : 1 )) "$count Plan calls over ${SECONDS_TOTAL} s, all OK ($codes)"
median() {  # FROM_FRACTION TO_FRACTION: median RSS (KiB) of the samples in that part of the run
  awk -v n="$SECONDS_TOTAL" -v a="$1" -v b="$2" '$1 >= n * a && $1 < n * b { print $2 }' \
    "$WORK/rss.tsv" | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] + 0 }'
}
warm=$(median 0.1 0.2)
post=$(median 0.5 0.6)
last=$(median 0.9 1.01)
peak=$(cut -f2 "$WORK/rss.tsv" | sort -n | tail -1)
# Under AddressSanitizer freed memory waits in its quarantine (up to 256 MB), so RSS says
# nothing about leaks there (LeakSanitizer checks those at exit): report, do not judge.
asan=0
if grep -a -m1 "AddressSanitizer" "$BUILD/server/mirage-server" >/dev/null 2>&1; then asan=1; fi
mem_check() {  # STATUS MESSAGE
  if [ "$asan" -eq 1 ]; then echo "soak: info $2 (an ASan build: not judged)"; else check "$1" "$2"; fi
}
growth=$((last - post))
limit=$(( post / 50 > 2048 ? post / 50 : 2048 ))
mem_check $(( growth <= limit ? 0 : 1 )) "no growth under load: RSS $((post / 1024)) MiB at 50-60%, $((last / 1024)) MiB at the end (${growth} KiB; limit $limit KiB)"
cost=$((post - warm))
mem_check $(( cost <= 16384 ? 0 : 1 )) "the reloads cost $((cost / 1024)) MiB once ($((warm / 1024)) MiB before them; limit 16 MiB); peak $((peak / 1024)) MiB"
echo "soak: $POLICY, $WORKERS streams on $CONNECTIONS connections, ${SECONDS_TOTAL} s: $qps Plan/s, p50 ${p50} us, p99 ${p99} us, max ${maxus} us"
if [ "$fail" -eq 0 ]; then echo "soak: PASS"; else echo "soak: FAIL"; exit 1; fi
