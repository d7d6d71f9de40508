#ifndef MIRAGE_ROBOT_BRIDGE_BRIDGE_CONFIG_H_
#define MIRAGE_ROBOT_BRIDGE_BRIDGE_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/geometry/pose.h"
#include "core/sim/link_model.h"
#include "proto/convert/sim_model.h"
#include "robot_bridge/control_loop.h"
#include "robot_bridge/planner_link.h"

namespace mirage::robot_bridge {

// Everything `mirage-bridge` is configured with (mirage.config.v1.BridgeConfig), defaults
// filled in; config/bridge.textproto lists every field with its default.
struct BridgeSettings {
  ControlLoopConfig loop;
  PlannerLinkOptions link;  // servers default to {"127.0.0.1:50051"}

  struct Sim {
    std::string world;  // a world file or number; empty: world 1 of data/barn
    std::string walls;  // empty: WORLD's folder/../containment_walls.txt
    bool real_time = false;
    uint64_t seed = 1;
    proto_convert::SimModelOptions model;  // robot model, outline, physics config
    // A simulated network to the servers (one way; the same back), in simulation time: the
    // robot's commands come across it (docs/remote_planning.md). Ideal: none, unless the link
    // mode is predictive or auto, whose horizons need one in simulation time.
    sim::LinkConfig network;
    // Whether the bridge's requests cross the simulated network (not in real time).
    bool UsesNetwork(const ControlLoopConfig& loop_config) const {
      return !real_time && (!network.Ideal() || loop_config.link_mode != LinkMode::kSync);
    }
  } sim;

  struct Ros {
    std::string scan_topic = "scan";
    std::string odom_topic = "odom";
    std::string goal_topic = "move_base_simple/goal";
    std::string cmd_vel_topic = "cmd_vel";
    std::string goal_reached_topic = "goal_reached";
    std::string odom_frame = "odom";
    geometry::Pose2 laser_mount;
  } ros;

  // The ROS 2 robot (Ros2RobotOptions, robot_bridge/ros2/ros2_robot.h, checks the names).
  struct Ros2 {
    std::string ns = "/";
    std::string scan_topic = "scan";
    std::string odom_topic = "odom";
    std::string goal_topic = "goal_pose";
    std::string cmd_vel_topic = "cmd_vel";
    std::string goal_reached_topic = "goal_reached";
    bool cmd_vel_stamped = false;
    std::string cmd_vel_frame = "base_link";
    std::string odom_frame = "odom";
    geometry::Pose2 laser_mount;
    int domain_id = -1;  // -1: $ROS_DOMAIN_ID, else 0
  } ros2;

  std::string log_level = "info";
  bool log_json = false;

  BridgeSettings();
  // InvalidArgument naming the field.
  absl::Status Validate() const;
};

// Parses text-proto (mirage.config.v1.BridgeConfig) over the defaults. Unknown fields, syntax
// errors and invalid values are InvalidArgument naming 'name' and the line or field.
absl::StatusOr<BridgeSettings> ParseBridgeConfig(absl::string_view text, absl::string_view name);

// Reads and parses a bridge config file; an empty path gives the defaults.
absl::StatusOr<BridgeSettings> LoadBridgeConfig(const std::string& path);

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_BRIDGE_CONFIG_H_
