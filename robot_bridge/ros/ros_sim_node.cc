#include "robot_bridge/ros/ros_sim_node.h"

#include <ros/master.h>

#include <geometry_msgs/PoseStamped.h>

#include <cmath>
#include <cstdio>
#include <thread>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/sim/barn_paths.h"
#include "robot_bridge/ros/ros_convert.h"

namespace mirage::robot_bridge {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

void RosSimNode::CommandInbox::OnTwist(const geometry_msgs::Twist::ConstPtr& msg) {
  command = {msg->linear.x, msg->angular.z};
  if (!std::isfinite(command.v) || !std::isfinite(command.w)) command = {};
  received = Clock::now();
  ++count;
}

RosSimNode::RosSimNode(const RosSimOptions& options, sim::BarnWorld world,
                       const sim::EpisodeConfig& config)
    : options_(options), config_(config), episode_(std::move(world), config) {}

RosSimNode::~RosSimNode() = default;

absl::StatusOr<std::unique_ptr<RosSimNode>> RosSimNode::Create(const RosSimOptions& options) {
  absl::StatusOr<std::string> world_path = sim::ResolveBarnWorld(options.world);
  if (!world_path.ok()) return world_path.status();
  const std::string walls = options.walls.empty() ? sim::WallsBeside(*world_path) : options.walls;
  absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(*world_path, walls);
  if (!world.ok()) return world.status();
  sim::EpisodeConfig config;
  config.control_period = 1.0 / options.rate_hz;
  config.seed = options.seed;
  if (absl::Status s = proto_convert::ApplySimModel(options.sim_model, &config); !s.ok()) return s;
  if (absl::Status s = config.Validate(); !s.ok()) return s;
  return std::unique_ptr<RosSimNode>(new RosSimNode(options, *std::move(world), config));
}

// Fails clearly instead of roscpp's "retrying" forever when there is no master.
absl::Status RosSimNode::WaitForMaster() const {
  const Clock::time_point deadline = Clock::now() + Seconds(options_.master_timeout_s);
  while (!ros::master::check()) {
    if (Clock::now() >= deadline || !ros::ok()) {
      return absl::UnavailableError(absl::StrFormat("no ROS master at %s answered within %g s",
                                                    ros::master::getURI(),
                                                    options_.master_timeout_s));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return absl::OkStatus();
}

void RosSimNode::PublishGoal() {
  goal_pub_ = nh_->advertise<geometry_msgs::PoseStamped>("move_base_simple/goal", 1,
                                                         /*latch=*/true);
  const sim::BarnWorld& w = world();
  geometry_msgs::PoseStamped goal;
  goal.header.stamp = ros::Time::now();
  goal.header.frame_id = options_.odom_frame;
  goal.pose.position.x = w.goal.x;
  goal.pose.position.y = w.goal.y;
  goal.pose.orientation = QuaternionFromYaw(std::atan2(w.goal.y - w.start.y, w.goal.x - w.start.x));
  goal_pub_.publish(goal);
}

absl::Status RosSimNode::Start() {
  if (absl::Status s = WaitForMaster(); !s.ok()) return s;
  nh_.emplace();
  cmd_sub_ = nh_->subscribe("cmd_vel", 1, &CommandInbox::OnTwist, &inbox_,
                            ros::TransportHints().tcpNoDelay());
  scan_pub_ = nh_->advertise<sensor_msgs::LaserScan>("scan", 1);
  odom_pub_ = nh_->advertise<nav_msgs::Odometry>("odom", 1);
  if (options_.publish_goal) PublishGoal();
  std::printf(
      "mirage-ros-sim: world %d at %g Hz, %s sim; publishing %s %s%s%s, listening on %s\n",
      world().index, options_.rate_hz, proto_convert::DescribeSimModel(options_.sim_model).c_str(),
      scan_pub_.getTopic().c_str(), odom_pub_.getTopic().c_str(), options_.publish_goal ? " " : "",
      options_.publish_goal ? goal_pub_.getTopic().c_str() : "", cmd_sub_.getTopic().c_str());
  std::fflush(stdout);
  scan_.header.frame_id = options_.laser_frame;
  odom_.header.frame_id = options_.odom_frame;
  odom_.child_frame_id = options_.base_frame;
  return absl::OkStatus();
}

void RosSimNode::PublishReadings() {
  const sim::Observation& obs = episode_.Observe();
  const ros::Time stamp = ros::Time::now();
  scan_.header.stamp = stamp;
  ScanToMessage(config_.lidar, obs.ranges, &scan_);
  scan_.scan_time = static_cast<float>(config_.control_period);
  scan_pub_.publish(scan_);
  odom_.header.stamp = stamp;
  odom_.pose.pose.position.x = obs.pose.x;
  odom_.pose.pose.position.y = obs.pose.y;
  odom_.pose.pose.orientation = QuaternionFromYaw(obs.pose.yaw);
  odom_.twist.twist.linear.x = obs.velocity.v;
  odom_.twist.twist.angular.z = obs.velocity.w;
  odom_pub_.publish(odom_);
}

absl::Status RosSimNode::Run() {
  const Clock::duration period = Seconds(config_.control_period);
  const Clock::duration cmd_timeout = Seconds(options_.cmd_timeout_s);
  bool started = false;
  long overruns = 0;
  Clock::time_point next = Clock::now();
  while (ros::ok()) {
    ros::spinOnce();
    if (!started && inbox_.count > 0) started = true;
    if (started) {
      const bool fresh = Clock::now() - inbox_.received <= cmd_timeout;
      episode_.Step(fresh ? inbox_.command : robot::Twist{});
      if (episode_.done()) break;
    }
    PublishReadings();
    next += period;
    const Clock::time_point now = Clock::now();
    if (now > next + period) {  // more than a period late: skip ahead instead of rushing
      ++overruns;
      next = now;
    }
    std::this_thread::sleep_until(next);
  }
  return Report(overruns);
}

void RosSimNode::Stop() { ros::requestShutdown(); }

absl::Status RosSimNode::Report(long overruns) {
  const sim::EpisodeResult& r = episode_.result();
  const int index = world().index;
  if (!episode_.done()) {
    std::printf("mirage-ros-sim: world %d: stopped before the end (t %.2f s, %ld commands)\n",
                index, episode_.t(), inbox_.count);
    exit_code_ = 4;
    return absl::OkStatus();
  }
  const char* outcome = r.success ? "reached the goal" : r.collision ? "collided" : "timed out";
  std::printf(
      "mirage-ros-sim: world %d: %s in %.2f s (BARN time), score %.4f (4-8 clip: %.4f); "
      "%d steps, %ld commands, %ld overruns\n",
      index, outcome, r.time, r.score, r.score_4_8, r.steps, inbox_.count, overruns);
  if (!options_.trajectory_out.empty()) {
    if (absl::Status s = sim::WriteTrajectoryCsv(options_.trajectory_out, r.trajectory); !s.ok()) {
      return s;
    }
    std::printf("  trajectory: %s\n", options_.trajectory_out.c_str());
  }
  std::fflush(stdout);
  exit_code_ = r.success ? 0 : r.collision ? 2 : 3;
  return absl::OkStatus();
}

}  // namespace mirage::robot_bridge
