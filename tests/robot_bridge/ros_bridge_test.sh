#!/usr/bin/env bash
# End-to-end over ROS 1: a real roscore on 127.0.0.1 (a free port), a real mirage-server on
# port 0, `mirage-bridge --robot ros` and mirage-ros-sim (a BARN world in real time behind
# scan/odom/cmd_vel). Goals published on move_base_simple/goal with rostopic drive the robot
# with the loop closed through ROS and gRPC: one on the way (reported on goal_reached, the robot
# held there), then the world's goal (the simulator's run succeeds); cmd_vel carries the
# bridge's commands; killing the server stops the robot (zero cmd_vel, the reason logged).
# Usage: ros_bridge_test.sh MIRAGE_BRIDGE MIRAGE_ROS_SIM MIRAGE_SERVER MODELS_DIR BARN_DIR
set -euo pipefail
BRIDGE="$1"
SIM="$2"
SERVER="$3"
MODELS="$4"
BARN="$5"
WORK="$(mktemp -d)"
CORE_PID="" SERVER_PID="" BRIDGE_PID="" SIM_PID=""
cleanup() {
  for pid in "$SIM_PID" "$BRIDGE_PID" "$SERVER_PID"; do
    [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null || true
  done
  if [ -n "$CORE_PID" ]; then
    kill -TERM -- "-$CORE_PID" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "$CORE_PID" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$CORE_PID" 2>/dev/null || true
  fi
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in bridge.log sim.out; do [ -f "$WORK/$f" ] && { echo "--- $f" >&2; tail -20 "$WORK/$f" >&2; }; done
  exit 1
}
free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}
export ROS_HOME="$WORK/ros_home" ROS_LOG_DIR="$WORK/ros_home/log"
export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
unset ROS_NAMESPACE
if [ -n "${MIRAGE_BARN_DIR:-}" ]; then BARN="$MIRAGE_BARN_DIR"; fi

for attempt in 1 2 3; do
  PORT="$(free_port)"
  export ROS_MASTER_URI="http://127.0.0.1:$PORT"
  setsid roscore -p "$PORT" > "$WORK/roscore.out" 2>&1 &
  CORE_PID=$!
  for _ in $(seq 1 300); do
    rostopic list > /dev/null 2>&1 && break
    kill -0 "$CORE_PID" 2>/dev/null || break
    sleep 0.1
  done
  rostopic list > /dev/null 2>&1 && break
  kill -KILL -- "-$CORE_PID" 2>/dev/null || true
  CORE_PID=""
  [ "$attempt" = 3 ] && fail "roscore did not come up: $(cat "$WORK/roscore.out")"
done

"$SERVER" --address 127.0.0.1:0 --models "$MODELS" --log-level warn > "$WORK/server.out" 2>&1 &
SERVER_PID=$!
for _ in $(seq 1 100); do grep -q "listening on" "$WORK/server.out" && break; sleep 0.1; done
GRPC_PORT="$(sed -n 's/.*listening on 127.0.0.1:\([0-9]*\).*/\1/p' "$WORK/server.out")"
[ -n "$GRPC_PORT" ] || fail "server did not start: $(cat "$WORK/server.out")"

# World 1 from its start; the goal comes from the test below, not from the simulator.
"$SIM" --world "$BARN/worlds/world_001.txt" --walls "$BARN/containment_walls.txt" \
  > "$WORK/sim.out" 2>&1 &
SIM_PID=$!
"$BRIDGE" --robot ros --policy lfh-1.0 --server "127.0.0.1:$GRPC_PORT" > "$WORK/bridge.out" \
  2> "$WORK/bridge.log" &
BRIDGE_PID=$!
for _ in $(seq 1 200); do  # the bridge is up: subscribed, and its loop running
  grep -q "waiting for a goal" "$WORK/bridge.log" && break
  kill -0 "$BRIDGE_PID" 2>/dev/null || fail "the bridge exited"
  sleep 0.1
done
grep -q "waiting for a goal" "$WORK/bridge.log" || fail "the bridge did not start waiting for a goal"
rosnode list 2>/dev/null | grep "^/mirage_bridge$" >/dev/null || fail "no /mirage_bridge node"

# First a goal on the way (a point the robot passes on world 1, in the odometry frame = the
# world frame here): the bridge drives there, reports it on goal_reached and holds the robot.
rostopic pub -1 /move_base_simple/goal geometry_msgs/PoseStamped \
  '{header: {frame_id: "odom"}, pose: {position: {x: -1.75, y: 5.9}, orientation: {w: 1.0}}}' \
  > /dev/null
timeout 10 rostopic echo -n 1 /cmd_vel > "$WORK/cmd.txt" || fail "no cmd_vel"
grep -q "linear:" "$WORK/cmd.txt" || fail "cmd_vel: $(cat "$WORK/cmd.txt")"
timeout 40 rostopic echo -n 1 /goal_reached > "$WORK/reached.txt" || fail "no goal_reached"
grep -q "y: 5.9" "$WORK/reached.txt" || fail "goal_reached: $(cat "$WORK/reached.txt")"
kill -0 "$SIM_PID" 2>/dev/null || fail "the simulated robot ended at the first goal"
grep -q "goal reached" "$WORK/bridge.log" || fail "the bridge did not log the goal"

# Then the world's goal (goal_xy -2.25 13.0): the simulator ends the run there.
rostopic pub -1 /move_base_simple/goal geometry_msgs/PoseStamped \
  '{header: {frame_id: "odom"}, pose: {position: {x: -2.25, y: 13.0}, orientation: {w: 1.0}}}' \
  > /dev/null
for _ in $(seq 1 600); do kill -0 "$SIM_PID" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$SIM_PID" 2>/dev/null; then fail "the robot did not finish within 60 s"; fi
set +e
wait "$SIM_PID"
sim_status=$?
set -e
SIM_PID=""
[ "$sim_status" -eq 0 ] || fail "mirage-ros-sim exit $sim_status: $(cat "$WORK/sim.out")"
grep -q "reached the goal" "$WORK/sim.out" || fail "outcome: $(cat "$WORK/sim.out")"

# A second run: the server killed mid-drive -> the bridge commands zero and says why.
"$SIM" --world "$BARN/worlds/world_001.txt" --walls "$BARN/containment_walls.txt" \
  > "$WORK/sim2.out" 2>&1 &
SIM_PID=$!
sleep 1
rostopic pub -1 /move_base_simple/goal geometry_msgs/PoseStamped \
  '{header: {frame_id: "odom"}, pose: {position: {x: -2.25, y: 13.0}, orientation: {w: 1.0}}}' \
  > /dev/null
sleep 2
kill -KILL "$SERVER_PID"
SERVER_PID=""
sleep 0.5
timeout 10 rostopic echo -n 1 /cmd_vel > "$WORK/cmd_stopped.txt" || fail "no cmd_vel after the kill"
grep -A1 "linear:" "$WORK/cmd_stopped.txt" | grep "x: 0.0" >/dev/null ||
  fail "cmd_vel after the server died: $(cat "$WORK/cmd_stopped.txt")"
grep -q "safety stop" "$WORK/bridge.log" || fail "no safety stop logged"
grep "safety stop" "$WORK/bridge.log" | grep "server" >/dev/null || fail "stop reason: $(grep 'safety stop' "$WORK/bridge.log")"

# SIGTERM stops the bridge cleanly.
kill -TERM "$BRIDGE_PID"
set +e
wait "$BRIDGE_PID"
bridge_status=$?
set -e
BRIDGE_PID=""
[ "$bridge_status" -eq 0 ] || fail "bridge exit $bridge_status after SIGTERM"
echo "PASS"
