#ifndef MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_ROBOT_H_
#define MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_ROBOT_H_

// A robot on ROS 2 topics, spoken on DDS directly (Cyclone DDS): ROS 2's topic and type names,
// its CDR and its QoS, so it talks to ROS 2 nodes on either RMW (rmw_fastrtps, rmw_cyclonedds)
// with no ROS 2 installed. No DDS header is included here; link mirage::robot_bridge_ros2, which
// defines MIRAGE_HAVE_ROS2 for its users.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/geometry/pose.h"
#include "robot_bridge/readings_inbox.h"
#include "robot_bridge/robot_backend.h"

namespace mirage::robot_bridge {

// Topics, frames and the domain of a Ros2Robot. Topic names are ROS 2 names: relative ones
// ("scan") resolve in 'ns', absolute ones ("/scan") stay; on the wire each is "rt" + the full
// name. The defaults in the root namespace are ROS 2's usual /scan, /odom, /goal_pose (RViz2's
// "2D Goal Pose"), /cmd_vel and /goal_reached.
struct Ros2RobotOptions {
  std::string ns = "/";                   // the node's namespace ("/" or "/a/b")
  std::string scan_topic = "scan";        // in: sensor_msgs/LaserScan
  std::string odom_topic = "odom";        // in: nav_msgs/Odometry
  std::string goal_topic = "goal_pose";   // in: geometry_msgs/PoseStamped
  std::string cmd_vel_topic = "cmd_vel";  // out: geometry_msgs/Twist (or TwistStamped)
  // Out, latched (transient local): geometry_msgs/PoseStamped, the goal message as it was
  // received, once per goal when it is reached.
  std::string goal_reached_topic = "goal_reached";
  // cmd_vel as geometry_msgs/TwistStamped (Nav2's and ros2_control's diff_drive_controller's
  // choice since Jazzy) stamped with this machine's wall clock, in cmd_vel_frame.
  bool cmd_vel_stamped = false;
  std::string cmd_vel_frame = "base_link";
  // The odometry frame: Odometry and goal messages in another frame are refused (logged); a
  // leading '/' is ignored. Empty: every frame is taken as the odometry frame.
  std::string odom_frame = "odom";
  // The laser's pose in the base frame (the base_link -> laser transform of the robot's URDF).
  geometry::Pose2 laser_mount;
  // The DDS domain: >= 0 that one, -1 $ROS_DOMAIN_ID (0 when unset), as ROS 2 nodes do.
  int domain_id = -1;

  // InvalidArgument naming the field: a bad namespace or topic name, a non-finite mount, a
  // domain outside [-1, 232], an empty cmd_vel_frame for stamped commands.
  absl::Status Validate() const;
};

// RobotBackend on ROS 2 topics. Subscriptions and their QoS:
//   scan, odom: BEST_EFFORT, VOLATILE, KEEP_LAST 1 - matches the sensor-data publishers of
//     drivers and the reliable ones of simulators alike;
//   goal: three readers - RELIABLE VOLATILE (RViz2's "2D Goal Pose" and other reliable
//     writers; a goal sent while discovery is still one-sided is retransmitted), BEST_EFFORT
//     VOLATILE (best-effort writers) and RELIABLE TRANSIENT_LOCAL (a latched goal published
//     before the bridge came up); a goal several deliver counts once (its writer and source
//     time);
//   cmd_vel: RELIABLE, VOLATILE, KEEP_LAST 1; goal_reached: RELIABLE, TRANSIENT_LOCAL, depth 1.
// Messages are taken on a thread of its own (a DDS waitset) and kept newest-only.
//
// Clock: Now() is the process's monotonic clock (seconds since Create), and readings are
// stamped with it when they are taken, not with their header stamps, as RosRobot does: stale
// sensors are measured as the bridge sees them, whatever the robot's clock.
// Several Ros2Robots may live in one process (each is a participant of its own).
class Ros2Robot : public RobotBackend {
 public:
  // Validates the options, resolves the domain (ROS_DOMAIN_ID), joins it and creates the
  // endpoints. InvalidArgument for bad options or ROS_DOMAIN_ID; Unavailable when DDS cannot
  // start (Cyclone's reason, CYCLONEDDS_URI named).
  static absl::StatusOr<std::unique_ptr<Ros2Robot>> Create(const Ros2RobotOptions& options);
  // Sends a zero command (reliable: Cyclone keeps the writer up to a second for its ack), then
  // stops the receiving thread and leaves the domain.
  ~Ros2Robot() override;
  Ros2Robot(const Ros2Robot&) = delete;
  Ros2Robot& operator=(const Ros2Robot&) = delete;

  std::string Name() const override;  // "ros2:<namespace> (domain N)"
  double Now() override;
  // Sleeps until Now() >= t; Cancelled once RequestStop was called (noticed within 20 ms).
  absl::Status WaitUntil(double t) override;
  // Thread-safe: WaitUntil returns Cancelled from now on.
  void RequestStop();

  // The newest valid message of each kind, stamped on arrival. Messages that cannot be used
  // (a bad LaserScan layout, non-finite values, the wrong frame) are dropped, with a warning
  // logged at most every 5 s per kind.
  std::optional<ScanReading> LatestScan() override;
  std::optional<OdometryReading> LatestOdometry() override;
  std::optional<GoalReading> LatestGoal() override;

  // Publishes (v, w) as linear.x and angular.z, the rest zero; a non-finite command as zero
  // (logged).
  void SendCommand(const robot::Twist& cmd) override;
  // Publishes the goal of 'sequence' on the goal-reached topic, once per goal (as RosRobot).
  void ReportGoalReached(uint64_t sequence) override;

  // The DDS topic names in use ("rt/scan", ...) and the domain, for logs and tests.
  struct Topics {
    std::string scan, odom, goal, cmd_vel, goal_reached;
    uint32_t domain = 0;
  };
  const Topics& topics() const;

  // What arrived and what was dropped, for logs and tests.
  using Stats = BackendStats;
  Stats stats() const;

  struct Impl;

 private:
  explicit Ros2Robot(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_ROBOT_H_
