#!/usr/bin/env bash
# End-to-end: the main job as a user runs it - a real mirage-server on port 0 and the real
# mirage-bridge driving the simulated robot through BARN worlds with shipped models, unary and
# streaming, printing the outcome and writing the trajectory, whose picture `mirage render
# --trajectory` draws (the bridge draws none: it links no Cairo); bad input refused before any
# server is asked.
# Usage: bridge_cli_test.sh MIRAGE_BRIDGE MIRAGE_SERVER MODELS_DIR BARN_DIR MIRAGE
set -euo pipefail
BRIDGE="$1"
SERVER="$2"
MODELS="$3"
BARN="$4"
MIRAGE="$5"
WORK="$(mktemp -d)"
cleanup() {
  [ -n "${PID:-}" ] && kill "$PID" 2>/dev/null && wait "$PID" 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export MIRAGE_BARN_DIR="$BARN"

"$SERVER" --address 127.0.0.1:0 --models "$MODELS" --log-level warn > "$WORK/server.out" 2>&1 &
PID=$!
for _ in $(seq 1 100); do
  grep -q "listening on" "$WORK/server.out" && break
  sleep 0.1
done
PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$WORK/server.out")"
[ -n "$PORT" ] || fail "server did not start: $(cat "$WORK/server.out")"

# The main job on two worlds, LfH unary and HLSD with its safety layer over PlanStream.
"$BRIDGE" --world 1 --policy lfh-1.0 --server "127.0.0.1:$PORT" --log-level warn \
  --trajectory "$WORK/w1.csv" > "$WORK/w1.txt" ||
  fail "world 1 (exit $?): $(cat "$WORK/w1.txt")"
grep -q "world_001.txt: reached the goal in" "$WORK/w1.txt" || fail "outcome: $(cat "$WORK/w1.txt")"
grep -q "score 0\.[0-9]" "$WORK/w1.txt" || fail "no score: $(cat "$WORK/w1.txt")"
head -1 "$WORK/w1.csv" | grep "^t,x,y,yaw$" >/dev/null || fail "trajectory header"
[ "$(wc -l < "$WORK/w1.csv")" -gt 100 ] || fail "trajectory too short"
grep -q "  trajectory: $WORK/w1.csv" "$WORK/w1.txt" || fail "trajectory not named: $(cat "$WORK/w1.txt")"
"$MIRAGE" render --trajectory "$WORK/w1.csv" --world 1 -o "$WORK/w1.png" > "$WORK/r1.txt" ||
  fail "render (exit $?)"
# The picture's outcome is the BARN rules' verdict on the file: the bridge's, to 20 ms (the
# file holds t to 0.1 ms and x, y to 1 um, so the timer's start can fall a sub-step apart).
T1="$(sed -n 's/.*reached the goal in \([0-9.]*\) s.*/\1/p' "$WORK/w1.txt")"
R1="$(sed -n 's/.*world_001.txt: reached the goal, \([0-9.]*\) s.*/\1/p' "$WORK/r1.txt")"
[ -n "$R1" ] && awk -v a="$T1" -v b="$R1" 'BEGIN { d = a - b; exit !(d <= 0.02 && d >= -0.02) }' ||
  fail "render disagrees with the bridge ($T1 s): $(cat "$WORK/r1.txt")"
head -c 8 "$WORK/w1.png" | od -An -tx1 | grep "89 50 4e 47 0d 0a 1a 0a" >/dev/null || fail "not a PNG"
if "$BRIDGE" --world 1 --server "127.0.0.1:$PORT" --picture "$WORK/p.png" 2> /dev/null > /dev/null; then
  fail "--picture accepted"
fi
"$BRIDGE" --world 50 --policy hlsd-1.0-safety --stream --server "127.0.0.1:$PORT" \
  --log-level warn > "$WORK/w50.txt" || fail "world 50 (exit $?): $(cat "$WORK/w50.txt")"
grep -q "world_050.txt: reached the goal" "$WORK/w50.txt" || fail "stream: $(cat "$WORK/w50.txt")"

# The simulated robot by flag: the MuJoCo Jackal (--sim physics) reaches the goal of world 1
# with LfH; its outcome names the model. Bad choices are refused before the run: the chassis
# outline with the physics model (its bodies are the whole robot), a physics config with a
# bad value (the file and the field named).
"$BRIDGE" --world 1 --policy lfh-1.0 --sim physics --server "127.0.0.1:$PORT" --log-level warn \
  > "$WORK/p1.txt" || fail "physics world 1 (exit $?): $(cat "$WORK/p1.txt")"
grep -q "world_001.txt: reached the goal in" "$WORK/p1.txt" || fail "physics: $(cat "$WORK/p1.txt")"
grep -q "simulated robot: physics (jackal outline)" "$WORK/p1.txt" ||
  fail "physics not named: $(cat "$WORK/p1.txt")"
grep -q "simulated robot: kinematic (jackal outline)" "$WORK/w1.txt" ||
  fail "kinematic not named: $(cat "$WORK/w1.txt")"
if "$BRIDGE" --world 1 --sim physics --outline chassis --server "127.0.0.1:$PORT" \
  2> "$WORK/pc.err" > /dev/null; then fail "physics with the chassis outline accepted"; fi
grep -q "chassis" "$WORK/pc.err" || fail "physics + chassis: $(cat "$WORK/pc.err")"
printf 'timestep: -1\n' > "$WORK/physics.textproto"
if "$BRIDGE" --world 1 --sim physics --physics-config "$WORK/physics.textproto" \
  --server "127.0.0.1:$PORT" 2> "$WORK/pp.err" > /dev/null; then fail "bad physics config accepted"; fi
grep -q "physics.textproto.*timestep" "$WORK/pp.err" || fail "bad physics config: $(cat "$WORK/pp.err")"

# A simulated network in simulation time (--link-*): the new link drives world 1 across 50 ms
# each way with jitter and TCP-style stalls; the run is the same twice (seeded, and the robot
# waits for the server). The flags are refused with --real-time, with a ROS robot, out of range.
NET="--link-mode predictive --link-delay-ms 50 --link-jitter-ms 10 --link-loss 0.01 --link-stream"
for i in 1 2; do
  # shellcheck disable=SC2086
  "$BRIDGE" --world 1 --policy hlsd-1.0 $NET --server "127.0.0.1:$PORT" --log-level warn \
    --trajectory "$WORK/net$i.csv" > "$WORK/net$i.txt" ||
    fail "simulated network (exit $?): $(cat "$WORK/net$i.txt")"
done
grep -q "world_001.txt: reached the goal in" "$WORK/net1.txt" || fail "network: $(cat "$WORK/net1.txt")"
grep -q "simulated network (predictive link): 50.0 ms one way (normal jitter 10.0 ms), 1 % loss, in order" \
  "$WORK/net1.txt" || fail "network not described: $(cat "$WORK/net1.txt")"
cmp -s "$WORK/net1.csv" "$WORK/net2.csv" || fail "the simulated network's runs differ"
for bad in "--link-delay-ms 50 --real-time" "--link-loss 1" "--link-jitter pareto" \
  "--link-delay-ms 50 --robot ros"; do
  set +e
  # shellcheck disable=SC2086
  timeout 5 "$BRIDGE" --world 1 $bad --server "127.0.0.1:$PORT" > /dev/null 2> "$WORK/net.err"
  status=$?
  set -e
  [ "$status" -eq 2 ] || fail "'$bad': exit $status: $(cat "$WORK/net.err")"
  grep -q "link\|network" "$WORK/net.err" || fail "'$bad': $(cat "$WORK/net.err")"
done

# Bad input: an unknown key, a world that does not exist, an unknown policy (every cycle
# refused by the server: the robot never moves and the run times out, exit 3).
printf 'rate_hz: 20\nspeed: 3\n' > "$WORK/bad.textproto"
if "$BRIDGE" --config "$WORK/bad.textproto" 2> "$WORK/bad.err"; then fail "bad config accepted"; fi
grep -q "bad.textproto: 2:6: .*speed" "$WORK/bad.err" || fail "bad config: $(cat "$WORK/bad.err")"
if "$BRIDGE" --world 9999 --server "127.0.0.1:$PORT" 2> "$WORK/w.err"; then
  fail "a missing world was accepted"
fi
grep -q "world_9999" "$WORK/w.err" || fail "missing world: $(cat "$WORK/w.err")"
# Flags and files are checked before the bridge waits (connect_timeout_s, 2 s) for a server:
# with none listening, a bad world or physics config is refused at once.
for bad in "--world 9999" "--world 1 --sim physics --physics-config $WORK/physics.textproto"; do
  set +e
  # shellcheck disable=SC2086
  timeout 1.5 "$BRIDGE" $bad --server 127.0.0.1:1 > /dev/null 2> "$WORK/fast.err"
  status=$?
  set -e
  [ "$status" -eq 2 ] || fail "'$bad' with no server: exit $status (not refused at once)"
done
set +e
timeout 120 "$BRIDGE" --world 1 --policy no-such --server "127.0.0.1:$PORT" --log-level warn \
  > "$WORK/np.txt" 2> "$WORK/np.err"
status=$?
set -e
[ "$status" -eq 3 ] || fail "unknown policy: exit $status: $(cat "$WORK/np.txt" "$WORK/np.err")"
grep -q "timed out" "$WORK/np.txt" || fail "unknown policy outcome: $(cat "$WORK/np.txt")"
grep -q "NOT_FOUND" "$WORK/np.txt" || fail "unknown policy reason: $(cat "$WORK/np.txt")"
echo "PASS"
