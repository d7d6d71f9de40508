#!/usr/bin/env bash
# End-to-end over ROS 2 on DDS, across DDS implementations: a real mirage-server on port 0,
# `mirage-bridge --robot ros2` (Cyclone DDS), and on the robot's side the Fast DDS peer
# (ros2_fastdds_peer: a BARN world in real time behind rt/scan, rt/odom, rt/goal_pose, with
# types fastddsgen generated from the same IDL) or mirage-ros2-sim (Cyclone). On loopback only
# (both implementations' loopback configs), in a domain of its own.
#   (a) the peer sends a goal on the way, gets it back on goal_reached, sends the world's goal:
#       the run succeeds;
#   (b) the peer stops publishing scans: a zero cmd_vel follows within the scan timeout + 200 ms,
#       the reason ("scan stale") logged;
#   (c) the server killed mid-drive: a zero cmd_vel within 200 ms, the reason logged;
#   (d) SIGTERM: the bridge exits 0;
#   (e) mirage-ros2-sim with a latched goal published before the bridge comes up, cmd_vel as
#       TwistStamped: the run succeeds.
# Usage: ros2_bridge_test.sh MIRAGE_BRIDGE MIRAGE_ROS2_SIM FASTDDS_PEER MIRAGE_SERVER MODELS_DIR
#        BARN_DIR SOURCE_DIR DOMAIN
set -euo pipefail
BRIDGE="$1"
SIM="$2"
PEER="$3"
SERVER="$4"
MODELS="$5"
BARN="$6"
SRC="$7"
export ROS_DOMAIN_ID="$8"
export CYCLONEDDS_URI="file://$SRC/tests/robot_bridge/ros2/cyclonedds_loopback.xml"
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/tests/robot_bridge/ros2/fastdds_loopback.xml"
if [ -n "${MIRAGE_BARN_DIR:-}" ]; then BARN="$MIRAGE_BARN_DIR"; fi
WORLD=(--world "$BARN/worlds/world_001.txt" --walls "$BARN/containment_walls.txt")
WORK="$(mktemp -d)"
SERVER_PID="" BRIDGE_PID="" PEER_PID=""
cleanup() {
  for pid in "$PEER_PID" "$BRIDGE_PID" "$SERVER_PID"; do
    [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null || true
  done
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in bridge.log peer.out server.out; do
    [ -f "$WORK/$f" ] && { echo "--- $f" >&2; tail -25 "$WORK/$f" >&2; }
  done
  exit 1
}
# Waits up to $2 tenths of a second for process $1 to exit; its status in $STATUS.
wait_exit() {
  local pid="$1" tenths="$2"
  for _ in $(seq 1 "$tenths"); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2>/dev/null && return 1
  set +e
  wait "$pid"
  STATUS=$?
  set -e
  return 0
}
start_server() {
  "$SERVER" --address 127.0.0.1:0 --models "$MODELS" --log-level warn > "$WORK/server.out" 2>&1 &
  SERVER_PID=$!
  for _ in $(seq 1 100); do grep -q "listening on" "$WORK/server.out" && break; sleep 0.1; done
  GRPC_PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$WORK/server.out")"
  [ -n "$GRPC_PORT" ] || fail "server did not start: $(cat "$WORK/server.out")"
}
start_bridge() {  # extra flags...
  "$BRIDGE" --robot ros2 --policy lfh-1.0 --server "127.0.0.1:$GRPC_PORT" "$@" \
    > "$WORK/bridge.out" 2> "$WORK/bridge.log" &
  BRIDGE_PID=$!
}
wait_bridge_ready() {
  for _ in $(seq 1 200); do
    grep -q "ros2 robot up" "$WORK/bridge.log" && return 0
    kill -0 "$BRIDGE_PID" 2>/dev/null || fail "the bridge exited"
    sleep 0.1
  done
  fail "the bridge did not join the domain"
}
# The Fast DDS peer's environment (env execs it: $! is the peer). Under AddressSanitizer (the sanitize preset) without its new/delete size
# check: Debian's Fast DDS 2.9.1 deletes its statistics reader through a base of another size in
# delete_contained_entities (in the library, not in our code; ASan cannot suppress that check by
# library).
PEER_ENV=(env "ASAN_OPTIONS=${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}new_delete_type_mismatch=0")
run_peer() {  # timeout-tenths, peer flags...: runs the peer to its end; its status in $STATUS
  local tenths="$1"
  shift
  "${PEER_ENV[@]}" "$PEER" "${WORLD[@]}" "$@" > "$WORK/peer.out" 2>&1 &
  PEER_PID=$!
  wait_exit "$PEER_PID" "$tenths" || fail "the peer did not finish in $((tenths / 10)) s"
  PEER_PID=""
}

start_server
start_bridge
wait_bridge_ready
grep -q "rt/cmd_vel" "$WORK/bridge.log" || fail "topics: $(grep 'ros2 robot up' "$WORK/bridge.log")"

# (a) A goal on the way (a point the robot passes on world 1, in the odometry frame = the world
# frame here), reported on goal_reached, then the world's goal (goal_xy -2.25 13.0).
run_peer 900 --goal -1.75,5.9 --goal -2.25,13.0
[ "$STATUS" -eq 0 ] || fail "(a) peer exit $STATUS"
grep -q "goal_reached -1.75 5.9" "$WORK/peer.out" || fail "(a) no goal_reached for the waypoint"
grep -q "reached the goal" "$WORK/peer.out" || fail "(a) outcome: $(cat "$WORK/peer.out")"
grep -q " 0 check failures" "$WORK/peer.out" || fail "(a) cmd_vel checks: $(tail -1 "$WORK/peer.out")"
grep -q "goal reached" "$WORK/bridge.log" || fail "(a) the bridge did not log the goal"
echo "(a) $(grep 'reached the goal' "$WORK/peer.out")"

# (b) A scan dropout two seconds into the drive: the robot is stopped.
run_peer 300 --drop-scans-after 2 --stop-within-ms 200 --scan-timeout-ms 150
[ "$STATUS" -eq 0 ] || fail "(b) peer exit $STATUS"
echo "(b) $(grep 'ms after' "$WORK/peer.out")"
grep "safety stop" "$WORK/bridge.log" | grep "scan stale" > /dev/null ||
  fail "(b) stop reason: $(grep 'safety stop' "$WORK/bridge.log" | tail -2)"

# (c) The server killed mid-drive: a zero cmd_vel within 200 ms, and the reason.
"${PEER_ENV[@]}" "$PEER" "${WORLD[@]}" --measure-stop --stop-within-ms 200 > "$WORK/peer.out" 2>&1 &
PEER_PID=$!
for _ in $(seq 1 100); do grep -q "publishing" "$WORK/peer.out" && break; sleep 0.1; done
sleep 3
kill -0 "$PEER_PID" 2>/dev/null || fail "(c) the peer ended before the kill"
kill -KILL "$SERVER_PID"
kill -USR1 "$PEER_PID"
SERVER_PID=""
wait_exit "$PEER_PID" 100 || fail "(c) the peer did not finish"
PEER_PID=""
[ "$STATUS" -eq 0 ] || fail "(c) peer exit $STATUS"
grep -q " 0 check failures" "$WORK/peer.out" || fail "(c) checks: $(tail -3 "$WORK/peer.out")"
echo "(c) $(grep 'ms after' "$WORK/peer.out")"
grep "safety stop" "$WORK/bridge.log" | grep "server" > /dev/null ||
  fail "(c) stop reason: $(grep 'safety stop' "$WORK/bridge.log" | tail -2)"

# (d) SIGTERM stops the bridge cleanly.
kill -TERM "$BRIDGE_PID"
wait_exit "$BRIDGE_PID" 50 || fail "(d) the bridge did not exit after SIGTERM"
BRIDGE_PID=""
[ "$STATUS" -eq 0 ] || fail "(d) bridge exit $STATUS after SIGTERM"

# (e) Cyclone on both sides: mirage-ros2-sim publishes the world's goal latched before the
# bridge is up; cmd_vel as TwistStamped on both.
start_server
printf 'ros2 { cmd_vel_stamped: true }\n' > "$WORK/stamped.textproto"
"$SIM" "${WORLD[@]}" --publish-goal --cmd-vel-stamped > "$WORK/peer.out" 2>&1 &
PEER_PID=$!
sleep 0.5
start_bridge --config "$WORK/stamped.textproto"
wait_exit "$PEER_PID" 900 || fail "(e) mirage-ros2-sim did not finish"
PEER_PID=""
[ "$STATUS" -eq 0 ] || fail "(e) mirage-ros2-sim exit $STATUS: $(cat "$WORK/peer.out")"
grep -q "reached the goal" "$WORK/peer.out" || fail "(e) outcome: $(cat "$WORK/peer.out")"
grep -q '"cmd_vel_stamped": true\|cmd_vel_stamped=true' "$WORK/bridge.log" ||
  fail "(e) the bridge was not stamped: $(grep 'ros2 robot up' "$WORK/bridge.log")"
echo "(e) $(grep 'reached the goal' "$WORK/peer.out")"
echo "PASS"
