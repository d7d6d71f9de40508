#!/usr/bin/env bash
# The ROS 1 robot backend against a real roscore on 127.0.0.1 (a free port, its own ROS_HOME):
# RosRobot with in-process peers (ros_robot_test), its wait cancelled by a node shutdown,
# mirage-ros-sim driven through a RosRobot (ros_sim_test), `rostopic echo` of the simulator's
# topics, and both failing clearly when no master answers. roscore and every child are stopped on exit.
# Usage: ros_robot_test.sh ROS_ROBOT_TEST ROS_SIM_TEST MIRAGE_ROS_SIM BARN_DIR
set -euo pipefail
ROBOT_TEST="$1"
SIM_TEST="$2"
SIM="$3"
BARN="$4"
WORK="$(mktemp -d)"
CORE_PID=""
SIM_PID=""
cleanup() {
  [ -n "$SIM_PID" ] && kill -KILL "$SIM_PID" 2>/dev/null || true
  if [ -n "$CORE_PID" ]; then
    # roscore leads its own process group (setsid): rosmaster and rosout go with it.
    kill -TERM -- "-$CORE_PID" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "$CORE_PID" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$CORE_PID" 2>/dev/null || true
  fi
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

export ROS_HOME="$WORK/ros_home" ROS_LOG_DIR="$WORK/ros_home/log"
export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
unset ROS_NAMESPACE
# $MIRAGE_BARN_DIR wins over the argument, as in tests/support/barn_dir.h.
if [ -n "${MIRAGE_BARN_DIR:-}" ]; then BARN="$MIRAGE_BARN_DIR"; fi
export MIRAGE_BARN_DIR="$BARN"
T0=$(date +%s)

# No master: both fail within their timeouts, with the URI in the message.
DEAD="http://127.0.0.1:$(free_port)"
MIRAGE_ROS_TEST_DEAD_MASTER="$DEAD" ROS_MASTER_URI="$DEAD" \
  "$ROBOT_TEST" --gtest_filter='RosRobotNoMasterTest.*' > "$WORK/nomaster.out" 2>&1 ||
  fail "no-master test: $(cat "$WORK/nomaster.out")"
grep -q "\[  PASSED  \] 1 test" "$WORK/nomaster.out" || fail "no-master: $(cat "$WORK/nomaster.out")"
if ROS_MASTER_URI="$DEAD" "$SIM" --world 1 --master-timeout 1 > "$WORK/sim_nomaster.out" 2>&1; then
  fail "mirage-ros-sim ran without a master"
fi
grep -q "no ROS master at $DEAD" "$WORK/sim_nomaster.out" ||
  fail "mirage-ros-sim without a master: $(cat "$WORK/sim_nomaster.out")"

# roscore on a free port (another process may take the port first: try a few).
for attempt in 1 2 3; do
  PORT="$(free_port)"
  export ROS_MASTER_URI="http://127.0.0.1:$PORT"
  setsid roscore -p "$PORT" > "$WORK/roscore.out" 2>&1 &
  CORE_PID=$!
  for _ in $(seq 1 300); do  # up to 30 s; usually 2-3 s
    rostopic list > /dev/null 2>&1 && break
    kill -0 "$CORE_PID" 2>/dev/null || break
    sleep 0.1
  done
  rostopic list > /dev/null 2>&1 && break
  kill -KILL -- "-$CORE_PID" 2>/dev/null || true
  CORE_PID=""
  [ "$attempt" = 3 ] && fail "roscore did not come up: $(cat "$WORK/roscore.out")"
done
echo "roscore at $ROS_MASTER_URI after $(($(date +%s) - T0)) s"

"$ROBOT_TEST" --gtest_filter='RosRobotTest.*' || fail "ros_robot_test"
MIRAGE_ROS_TEST_SHUTDOWN=1 "$ROBOT_TEST" --gtest_filter='RosRobotShutdownTest.*' \
  > "$WORK/shutdown.out" 2>&1 || fail "shutdown test: $(cat "$WORK/shutdown.out")"
grep -q "\[  PASSED  \] 1 test" "$WORK/shutdown.out" || fail "shutdown: $(cat "$WORK/shutdown.out")"
"$SIM_TEST" || fail "ros_sim_test"

# The simulator's messages read by the standard tools (Python message classes, md5sums).
ROS_NAMESPACE=tools "$SIM" --world 5 --publish-goal > "$WORK/sim.out" 2>&1 &
SIM_PID=$!
timeout 20 rostopic echo -n 1 /tools/odom > "$WORK/odom.txt" || fail "no odometry: $(cat "$WORK/sim.out")"
grep -q 'frame_id: "odom"' "$WORK/odom.txt" || fail "odometry: $(cat "$WORK/odom.txt")"
grep -q 'child_frame_id: "base_link"' "$WORK/odom.txt" || fail "odometry: $(cat "$WORK/odom.txt")"
timeout 20 rostopic echo -n 1 /tools/move_base_simple/goal > "$WORK/goal.txt" || fail "no goal"
grep -q "y: 13.0" "$WORK/goal.txt" || fail "goal: $(cat "$WORK/goal.txt")"
timeout 20 rostopic echo -n 1 --noarr /tools/scan > "$WORK/scan.txt" || fail "no scan"
grep -q 'frame_id: "laser"' "$WORK/scan.txt" || fail "scan: $(cat "$WORK/scan.txt")"
kill -TERM "$SIM_PID"
status=0
wait "$SIM_PID" || status=$?
SIM_PID=""
[ "$status" = 4 ] || fail "interrupted simulator exited $status: $(cat "$WORK/sim.out")"
grep -q "stopped before the end" "$WORK/sim.out" || fail "sim: $(cat "$WORK/sim.out")"

echo "PASS ($(($(date +%s) - T0)) s)"
