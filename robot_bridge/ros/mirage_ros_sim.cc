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

#include <ros/master.h>
#include <ros/ros.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "CLI/CLI.hpp"
#include "absl/strings/str_format.h"
#include "core/sim/barn_paths.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "proto/convert/sim_model_flags.h"
#include "robot_bridge/ros/ros_convert.h"

namespace {

namespace robot_bridge = mirage::robot_bridge;
namespace sim = mirage::sim;
using Clock = std::chrono::steady_clock;

struct Flags {
  std::string world = "1";
  std::string walls;
  double rate_hz = 20.0;
  bool publish_goal = false;
  double cmd_timeout_s = 0.5;
  uint64_t seed = 1;
  double master_timeout_s = 10.0;
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string laser_frame = "laser";
  std::string trajectory_out;
  mirage::proto_convert::SimModelOptions sim_model;  // --sim, --outline, --physics-config
};

void OnSigterm(int) { ros::requestShutdown(); }

// The newest cmd_vel and when it came (steady clock).
struct CommandInbox {
  void OnTwist(const geometry_msgs::Twist::ConstPtr& msg) {
    command = {msg->linear.x, msg->angular.z};
    if (!std::isfinite(command.v) || !std::isfinite(command.w)) command = {};
    received = Clock::now();
    ++count;
  }
  mirage::robot::Twist command;
  Clock::time_point received;
  long count = 0;
};

int Run(const Flags& flags) {
  absl::StatusOr<std::string> world_path = sim::ResolveBarnWorld(flags.world);
  if (!world_path.ok()) {
    std::fprintf(stderr, "mirage-ros-sim: %s\n",
                 std::string(world_path.status().message()).c_str());
    return 1;
  }
  const std::string walls_path = flags.walls.empty() ? sim::WallsBeside(*world_path) : flags.walls;
  absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(*world_path, walls_path);
  if (!world.ok()) {
    std::fprintf(stderr, "mirage-ros-sim: %s\n", std::string(world.status().message()).c_str());
    return 1;
  }
  sim::EpisodeConfig config;
  config.control_period = 1.0 / flags.rate_hz;
  config.seed = flags.seed;
  if (absl::Status s = mirage::proto_convert::ApplySimModel(flags.sim_model, &config); !s.ok()) {
    std::fprintf(stderr, "mirage-ros-sim: %s\n", std::string(s.message()).c_str());
    return 1;
  }
  if (absl::Status s = config.Validate(); !s.ok()) {
    std::fprintf(stderr, "mirage-ros-sim: %s\n", std::string(s.message()).c_str());
    return 1;
  }

  // Fail clearly instead of roscpp's "retrying" forever when there is no master.
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(flags.master_timeout_s));
  while (!ros::master::check()) {
    if (Clock::now() >= deadline || !ros::ok()) {
      std::fprintf(stderr, "mirage-ros-sim: no ROS master at %s answered within %g s\n",
                   ros::master::getURI().c_str(), flags.master_timeout_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  ros::NodeHandle nh;
  CommandInbox inbox;
  ros::Subscriber cmd_sub = nh.subscribe("cmd_vel", 1, &CommandInbox::OnTwist, &inbox,
                                         ros::TransportHints().tcpNoDelay());
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("scan", 1);
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("odom", 1);
  ros::Publisher goal_pub;
  if (flags.publish_goal) {
    goal_pub = nh.advertise<geometry_msgs::PoseStamped>("move_base_simple/goal", 1,
                                                        /*latch=*/true);
    geometry_msgs::PoseStamped goal;
    goal.header.stamp = ros::Time::now();
    goal.header.frame_id = flags.odom_frame;
    goal.pose.position.x = world->goal.x;
    goal.pose.position.y = world->goal.y;
    goal.pose.orientation = robot_bridge::QuaternionFromYaw(
        std::atan2(world->goal.y - world->start.y, world->goal.x - world->start.x));
    goal_pub.publish(goal);
  }

  sim::Episode episode(*world, config);
  const int world_index = world->index;
  std::printf(
      "mirage-ros-sim: world %d at %g Hz, %s sim; publishing %s %s%s%s, listening on %s\n",
      world_index, flags.rate_hz, mirage::proto_convert::DescribeSimModel(flags.sim_model).c_str(),
      scan_pub.getTopic().c_str(), odom_pub.getTopic().c_str(), flags.publish_goal ? " " : "",
      flags.publish_goal ? goal_pub.getTopic().c_str() : "", cmd_sub.getTopic().c_str());
  std::fflush(stdout);

  sensor_msgs::LaserScan scan;
  scan.header.frame_id = flags.laser_frame;
  nav_msgs::Odometry odom;
  odom.header.frame_id = flags.odom_frame;
  odom.child_frame_id = flags.base_frame;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(config.control_period));
  const auto cmd_timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(flags.cmd_timeout_s));
  bool started = false;
  long overruns = 0;
  Clock::time_point next = Clock::now();
  while (ros::ok()) {
    ros::spinOnce();
    if (!started && inbox.count > 0) started = true;
    if (started) {
      const bool fresh = Clock::now() - inbox.received <= cmd_timeout;
      episode.Step(fresh ? inbox.command : mirage::robot::Twist{});
      if (episode.done()) break;
    }
    const sim::Observation& obs = episode.Observe();
    const ros::Time stamp = ros::Time::now();
    scan.header.stamp = stamp;
    robot_bridge::ScanToMessage(config.lidar, obs.ranges, &scan);
    scan.scan_time = static_cast<float>(config.control_period);
    scan_pub.publish(scan);
    odom.header.stamp = stamp;
    odom.pose.pose.position.x = obs.pose.x;
    odom.pose.pose.position.y = obs.pose.y;
    odom.pose.pose.orientation = robot_bridge::QuaternionFromYaw(obs.pose.yaw);
    odom.twist.twist.linear.x = obs.velocity.v;
    odom.twist.twist.angular.z = obs.velocity.w;
    odom_pub.publish(odom);

    next += period;
    const Clock::time_point now = Clock::now();
    if (now > next + period) {  // more than a period late: skip ahead instead of rushing
      ++overruns;
      next = now;
    }
    std::this_thread::sleep_until(next);
  }

  const sim::EpisodeResult& r = episode.result();
  if (!episode.done()) {
    std::printf("mirage-ros-sim: world %d: stopped before the end (t %.2f s, %ld commands)\n",
                world_index, episode.t(), inbox.count);
    return 4;
  }
  const char* outcome = r.success ? "reached the goal" : r.collision ? "collided" : "timed out";
  std::printf(
      "mirage-ros-sim: world %d: %s in %.2f s (BARN time), score %.4f (4-8 clip: %.4f); "
      "%d steps, %ld commands, %ld overruns\n",
      world_index, outcome, r.time, r.score, r.score_4_8, r.steps, inbox.count, overruns);
  if (!flags.trajectory_out.empty()) {
    if (absl::Status s = sim::WriteTrajectoryCsv(flags.trajectory_out, r.trajectory); !s.ok()) {
      std::fprintf(stderr, "mirage-ros-sim: %s\n", std::string(s.message()).c_str());
      return 1;
    }
    std::printf("  trajectory: %s\n", flags.trajectory_out.c_str());
  }
  std::fflush(stdout);
  return r.success ? 0 : r.collision ? 2 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  // ros::init takes the ROS arguments ("name:=value") out of argv; CLI11 parses the rest.
  ros::init(argc, argv, "mirage_ros_sim");
  std::signal(SIGTERM, OnSigterm);

  Flags flags;
  CLI::App app{"A simulated robot on ROS 1 topics: a BARN world stepped in real time."};
  app.add_option("--world", flags.world,
                 "BARN world number (of data/barn, or $MIRAGE_BARN_DIR) or world file")
      ->capture_default_str();
  app.add_option("--walls", flags.walls, "containment walls file (default: beside the worlds)");
  app.add_option("--rate", flags.rate_hz, "physics steps and sensor messages per second")
      ->check(CLI::Range(1.0, 200.0))
      ->capture_default_str();
  app.add_flag("--publish-goal", flags.publish_goal,
               "publish the world's goal (latched) on move_base_simple/goal");
  app.add_option("--cmd-timeout", flags.cmd_timeout_s,
                 "seconds a cmd_vel is held before the base stops on its own")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", flags.seed, "LiDAR noise seed")->capture_default_str();
  app.add_option("--master-timeout", flags.master_timeout_s, "seconds to wait for the master")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--odom-frame", flags.odom_frame, "frame of odometry and goal")
      ->capture_default_str();
  app.add_option("--base-frame", flags.base_frame, "odometry child frame")->capture_default_str();
  app.add_option("--laser-frame", flags.laser_frame, "frame of the scans")->capture_default_str();
  app.add_option("--trajectory", flags.trajectory_out, "write the run's trajectory CSV here");
  mirage::proto_convert::AddSimModelOptions(&app, &flags.sim_model);
  CLI11_PARSE(app, argc, argv);
  return Run(flags);
}
