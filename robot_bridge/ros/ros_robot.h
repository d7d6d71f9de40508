#ifndef MIRAGE_ROBOT_BRIDGE_ROS_ROS_ROBOT_H_
#define MIRAGE_ROBOT_BRIDGE_ROS_ROS_ROBOT_H_

// A robot on ROS 1 topics (roscpp). No ROS header is included here, so the bridge's main can
// construct one without ROS on its include path; link mirage::robot_bridge_ros, which defines
// MIRAGE_HAVE_ROS for its users.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/geometry/pose.h"
#include "robot_bridge/readings_inbox.h"
#include "robot_bridge/robot_backend.h"

namespace mirage::robot_bridge {

// Topics, frames and queues of a RosRobot. Topic names are ROS names: relative ones resolve in
// the node's namespace (ROS_NAMESPACE or the "__ns" remapping), "/x" is absolute.
struct RosRobotOptions {
  std::string scan_topic = "scan";                   // in: sensor_msgs/LaserScan
  std::string odom_topic = "odom";                   // in: nav_msgs/Odometry
  std::string goal_topic = "move_base_simple/goal";  // in: geometry_msgs/PoseStamped
  std::string cmd_vel_topic = "cmd_vel";             // out: geometry_msgs/Twist
  // Out, latched: geometry_msgs/PoseStamped, the goal message as it was received (header and
  // pose unchanged, so a sender can match it by stamp), once per goal when it is reached.
  std::string goal_reached_topic = "goal_reached";
  // The odometry frame: Odometry and goal messages whose header.frame_id is another frame are
  // refused (logged); a leading '/' is ignored. Empty: every frame is taken as the odometry
  // frame. Goals are positions: their orientation is not used.
  std::string odom_frame = "odom";
  // The laser's pose in the base frame (x, y metres, yaw radians; z is irrelevant in 2-D):
  // the scan layout's mount. Taken from here, not from tf: copy it from the robot's URDF (the
  // base_link -> laser transform). Zero: the laser at the base origin, facing forward.
  geometry::Pose2 laser_mount;
  // Subscriber queue lengths: 1 for sensors (only the newest matters); more for goals, so a
  // burst of goals is not lost before the newest wins. Publisher queue of cmd_vel.
  int scan_queue = 1;
  int odom_queue = 1;
  int goal_queue = 5;
  int cmd_vel_queue = 1;
  bool tcp_nodelay = true;  // ask publishers for TCP_NODELAY (no Nagle delay on small messages)
  // How long Create waits for the ROS master (ROS_MASTER_URI, or the "__master" remapping);
  // also the retry limit of later master calls (roscpp would otherwise retry forever).
  double master_timeout_s = 5.0;
  // Passed to ros::init as its remappings: "__master", "__ns", "__ip", "__hostname", "__name"
  // and topic remappings ("scan" -> "base_scan"), as "key:=value" on a ROS command line.
  std::map<std::string, std::string> remappings;
  // Install roscpp's SIGINT handler (Ctrl-C shuts the node down: WaitUntil returns Cancelled).
  // Off when the process handles SIGINT itself.
  bool sigint_handler = true;

  // InvalidArgument naming the field: a topic that is not a valid ROS name, a queue outside
  // [1, 1000], a non-finite mount, a timeout outside (0, 600] s.
  absl::Status Validate() const;
};

// RobotBackend on ROS 1 topics. Messages are received on a thread of its own (an AsyncSpinner
// on a private callback queue) and kept newest-only; the control loop reads them with Latest*.
//
// Clock: Now() is the process's monotonic clock (seconds since Create), and readings are
// stamped with it when they arrive, not with their header stamps. Staleness then measures what
// the bridge saw, and does not depend on the robot's clock being in sync with this machine's
// (another host, or /use_sim_time), nor on a driver's idea of stamps. Transport delay before
// arrival is not counted; with queues of 1 and TCP_NODELAY it is small.
//
// One ROS node per process: Create calls ros::init once, and the node lives until the process
// exits; one RosRobot may exist at a time (a later one, after the first is gone, reuses the
// node and must give the same node name).
class RosRobot : public RobotBackend {
 public:
  // Initialises ROS as node 'node_name' (remappings from 'options'), waits up to
  // options.master_timeout_s for the master, then subscribes and advertises.
  // InvalidArgument for bad options or a bad node name; FailedPrecondition when another
  // RosRobot exists or the node has another name; Unavailable naming the URI when the master
  // (roscpp's default without ROS_MASTER_URI: http://localhost:11311) does not answer in time.
  static absl::StatusOr<std::unique_ptr<RosRobot>> Create(const RosRobotOptions& options,
                                                          const std::string& node_name);
  // Sends a zero command (best effort), then unsubscribes and stops the receiving thread.
  ~RosRobot() override;
  RosRobot(const RosRobot&) = delete;
  RosRobot& operator=(const RosRobot&) = delete;

  std::string Name() const override;  // "ros:<node's full name>"
  double Now() override;
  // Sleeps until Now() >= t; Cancelled once ros::ok() is false (SIGINT, `rosnode kill`,
  // ros::shutdown), noticed within 20 ms.
  absl::Status WaitUntil(double t) override;

  // The newest valid message of each kind, stamped on arrival. Messages that cannot be used
  // (a bad LaserScan layout, non-finite values, the wrong frame) are dropped, with a warning
  // logged at most every 5 s per kind.
  std::optional<ScanReading> LatestScan() override;
  std::optional<OdometryReading> LatestOdometry() override;
  std::optional<GoalReading> LatestGoal() override;

  // Publishes geometry_msgs/Twist: linear.x = v, angular.z = w, the rest zero. A non-finite
  // command is sent as zero (and logged).
  void SendCommand(const robot::Twist& cmd) override;
  // Publishes the goal of 'sequence' on the goal-reached topic, once per goal: repeats, and
  // goals older than one reported already, are ignored; goals older than the 8 newest, or
  // never received, are logged and not published.
  void ReportGoalReached(uint64_t sequence) override;

  // What arrived and what was dropped, for logs and tests.
  using Stats = BackendStats;
  Stats stats() const;

 private:
  struct Impl;
  explicit RosRobot(std::unique_ptr<Impl> impl);

  std::unique_ptr<Impl> impl_;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_ROS_ROS_ROBOT_H_
