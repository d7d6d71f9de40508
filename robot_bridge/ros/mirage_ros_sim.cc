// mirage-ros-sim: a simulated robot on the ROS side, for tests and demos. It steps the built-in
// 2-D simulator (a sim::Episode on a BARN world) in real time and behaves like a robot's
// drivers: publishes sensor_msgs/LaserScan (frame "laser", the UST-10LX layout at the base
// origin) and nav_msgs/Odometry ("odom" -> "base_link"; the world frame is the odometry frame)
// every period, takes geometry_msgs/Twist on cmd_vel (held until the next one, zero once none
// came for --cmd-timeout seconds, as a base's watchdog does), optionally publishes the world's
// goal (latched) on move_base_simple/goal, and prints the outcome when the run ends.
//
// The run's clock starts at the first cmd_vel, so a bridge that takes a while to come up does
// not eat into the world's time limit. Topic names are relative: ROS_NAMESPACE or "__ns:=..."
// (any ROS remapping argument, e.g. "scan:=base_scan") places them.
// Exit status: 0 reached the goal, 2 collided, 3 timed out, 4 stopped before the end (SIGINT,
// SIGTERM, rosnode kill), 1 an error (bad world, no master).
// The node is robot_bridge/ros/ros_sim_node.h (RosSimNode); this file parses its flags.

#include <ros/ros.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "CLI/CLI.hpp"
#include "robot_bridge/realtime_sim_flags.h"
#include "robot_bridge/ros/ros_sim_node.h"

namespace {

namespace robot_bridge = mirage::robot_bridge;

void OnSigterm(int) { robot_bridge::RosSimNode::Stop(); }

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "mirage-ros-sim: %s\n", std::string(status.message()).c_str());
  return 1;
}

void AddFlags(CLI::App* app, robot_bridge::RosSimOptions* o) {
  robot_bridge::AddRealtimeSimFlags(app, &o->sim);
  app->add_flag("--publish-goal", o->publish_goal,
                "publish the world's goal (latched) on move_base_simple/goal");
  app->add_option("--master-timeout", o->master_timeout_s, "seconds to wait for the master")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--odom-frame", o->odom_frame, "frame of odometry and goal")
      ->capture_default_str();
  app->add_option("--base-frame", o->base_frame, "odometry child frame")->capture_default_str();
  app->add_option("--laser-frame", o->laser_frame, "frame of the scans")->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  // ros::init takes the ROS arguments ("name:=value") out of argv; CLI11 parses the rest.
  ros::init(argc, argv, "mirage_ros_sim");
  std::signal(SIGTERM, OnSigterm);

  robot_bridge::RosSimOptions options;
  CLI::App app{"A simulated robot on ROS 1 topics: a BARN world stepped in real time."};
  AddFlags(&app, &options);
  CLI11_PARSE(app, argc, argv);
  absl::StatusOr<std::unique_ptr<robot_bridge::RosSimNode>> node =
      robot_bridge::RosSimNode::Create(options);
  if (!node.ok()) return Fail(node.status());
  if (absl::Status s = (*node)->Start(); !s.ok()) return Fail(s);
  if (absl::Status s = (*node)->Run(); !s.ok()) return Fail(s);
  return (*node)->exit_code();
}
