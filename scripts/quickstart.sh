#!/usr/bin/env bash
# The main job: install what is missing, build, start a local planning server with the shipped
# models, and let the robot bridge drive the built-in simulated robot through a BARN world with
# a hallucination-trained policy through that server; prints the outcome (reached or not, BARN
# time and score) and where the trajectory and its picture are (drawn from the trajectory by
# `mirage render --trajectory`; the robot's binary draws none).
# Usage: scripts/quickstart.sh [--world N] [--policy NAME] [--server HOST:PORT] [--stream]
#                              [--real-time] [--sim kinematic|physics] [--outline KIND]
#   --world N        the BARN world (a number of data/barn/worlds), default 1
#   --policy NAME    lfh-1.0 (default), lfh-0.4, hlsd-1.0, hlsd-0.4, hlsd-*-safety, dwa
#   --server H:P     use a running server (repeat for replicas) instead of starting one
#   --stream         PlanStream sessions instead of unary requests
#   --real-time      pace the simulation with the wall clock (a 15 s drive takes 15 s)
#   --sim MODEL      kinematic (default) or physics (the MuJoCo Jackal; docs/physics.md)
#   --outline KIND   collision outline: jackal (chassis and wheels, default), chassis, fenders
set -euo pipefail
cd "$(dirname "$0")/.."
WORLD=1
POLICY=lfh-1.0
SERVERS=()
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --world) WORLD="$2"; shift 2 ;;
    --policy) POLICY="$2"; shift 2 ;;
    --server) SERVERS+=("$2"); shift 2 ;;
    --stream|--real-time) EXTRA+=("$1"); shift ;;
    --sim|--outline) EXTRA+=("$1" "$2"); shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "quickstart: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
OUT="out/quickstart"

scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target mirage-server mirage-bridge mirage
BUILD="build/release"

SERVER_PID=""
cleanup() {
  if [ -n "$SERVER_PID" ]; then kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; fi
}
trap cleanup EXIT
mkdir -p "$OUT"
if [ ${#SERVERS[@]} -eq 0 ]; then
  "$BUILD/server/mirage-server" --address 127.0.0.1:0 --models models --log-level warn \
    >"$OUT/server.out" 2>"$OUT/server.log" &
  SERVER_PID=$!
  for _ in $(seq 100); do
    grep -q "listening on" "$OUT/server.out" 2>/dev/null && break
    sleep 0.1
  done
  PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$OUT/server.out")"
  [ -n "$PORT" ] || { cat "$OUT/server.log" >&2; echo "quickstart: the server did not start" >&2; exit 1; }
  SERVERS=("127.0.0.1:$PORT")
  echo "mirage-server on 127.0.0.1:$PORT ($(head -1 "$OUT/server.out" | sed 's/; listening.*//'))"
fi
NAME="$(printf 'world_%03d' "$WORLD" 2>/dev/null || echo "$WORLD")"
OUTLINE=jackal
for ((i = 0; i < ${#EXTRA[@]}; i++)); do
  [ "${EXTRA[$i]}" = --outline ] && OUTLINE="${EXTRA[$((i + 1))]}"
done
set +e
"$BUILD/robot_bridge/mirage-bridge" --robot sim --world "$WORLD" --policy "$POLICY" \
  --server "$(IFS=,; echo "${SERVERS[*]}")" "${EXTRA[@]}" --log-level warn \
  --trajectory "$OUT/$NAME.$POLICY.csv"
status=$?
set -e
[ $status -le 3 ] || exit $status
# The run's picture, from its trajectory, with the outline it was checked with.
case "$WORLD" in *[!0-9]*) WORLD_FILE="$(basename "$WORLD")" ;; *) WORLD_FILE="$(printf 'world_%03d.txt' "$((10#$WORLD))")" ;; esac
"$BUILD/client/mirage" render --trajectory "$OUT/$NAME.$POLICY.csv" --world "$WORLD" \
  --outline "$OUTLINE" --label bridge --title "$WORLD_FILE, $POLICY through mirage-server" \
  -o "$OUT/$NAME.$POLICY.png" >/dev/null
echo "  picture: $OUT/$NAME.$POLICY.png"
exit 0
