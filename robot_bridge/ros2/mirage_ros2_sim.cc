// mirage-ros2-sim: a simulated robot on ROS 2 topics (DDS, no ROS 2 installed), for tests and
// demos; mirage-ros-sim's ROS 2 twin. It steps the built-in 2-D simulator on a BARN world in
// real time and behaves like a ROS 2 robot's drivers: publishes sensor_msgs/LaserScan on scan
// (frame "laser", sensor-data QoS: best effort) and nav_msgs/Odometry on odom ("odom" ->
// "base_link", reliable) every period, takes geometry_msgs/Twist (or TwistStamped) on cmd_vel
// (held until the next one, zero once none came for --cmd-timeout seconds, as a base's watchdog
// does), optionally publishes the world's goal latched (transient local) on goal_pose, and
// prints the outcome when the run ends.
//
// The run's clock starts at the first cmd_vel. Topics are in --namespace; the domain is
// --domain, else $ROS_DOMAIN_ID, else 0; Cyclone DDS reads its network settings from
// $CYCLONEDDS_URI.
// Exit status: 0 reached the goal, 2 collided, 3 timed out, 4 stopped before the end (SIGINT,
// SIGTERM), 1 an error (bad world, DDS could not start).
// The node is robot_bridge/ros2/ros2_sim_node.h (Ros2SimNode); this file parses its flags.

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "CLI/CLI.hpp"
#include "robot_bridge/realtime_sim_flags.h"
#include "robot_bridge/ros2/ros2_sim_node.h"

namespace {

namespace robot_bridge = mirage::robot_bridge;

void OnSignal(int) { robot_bridge::Ros2SimNode::Stop(); }

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "mirage-ros2-sim: %s\n", std::string(status.message()).c_str());
  return 1;
}

void AddFlags(CLI::App* app, robot_bridge::Ros2SimOptions* o) {
  robot_bridge::AddRealtimeSimFlags(app, &o->sim);
  app->add_option("--namespace", o->ns, "ROS 2 namespace of the topics")->capture_default_str();
  app->add_option("--domain", o->domain_id, "DDS domain (default: $ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app->add_flag("--publish-goal", o->publish_goal,
                "publish the world's goal (latched: transient local) on goal_pose");
  app->add_flag("--cmd-vel-stamped", o->cmd_vel_stamped,
                "take cmd_vel as geometry_msgs/TwistStamped (Jazzy's diff_drive_controller)");
  app->add_flag("--reliable-scan", o->reliable_scan,
                "publish scans reliable instead of best effort (sensor data)");
  app->add_option("--odom-frame", o->odom_frame, "frame of odometry and goal")
      ->capture_default_str();
  app->add_option("--base-frame", o->base_frame, "odometry child frame")->capture_default_str();
  app->add_option("--laser-frame", o->laser_frame, "frame of the scans")->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  robot_bridge::Ros2SimOptions options;
  CLI::App app{"A simulated robot on ROS 2 topics (DDS): a BARN world stepped in real time."};
  AddFlags(&app, &options);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  absl::StatusOr<std::unique_ptr<robot_bridge::Ros2SimNode>> node =
      robot_bridge::Ros2SimNode::Create(options);
  if (!node.ok()) return Fail(node.status());
  if (absl::Status s = (*node)->Start(); !s.ok()) return Fail(s);
  if (absl::Status s = (*node)->Run(); !s.ok()) return Fail(s);
  return (*node)->exit_code();
}
