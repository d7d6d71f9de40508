#include "robot_bridge/ros/ros_sim_node.h"

#include <ros/master.h>

#include <geometry_msgs/PoseStamped.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <utility>

#include "absl/strings/str_format.h"
#include "robot_bridge/ros/ros_convert.h"

namespace mirage::robot_bridge {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

void RosSimNode::OnTwist(const geometry_msgs::Twist::ConstPtr& msg) {
  loop_->OnCommand({msg->linear.x, msg->angular.z});
}

RosSimNode::RosSimNode(const RosSimOptions& options, std::unique_ptr<RealtimeSimLoop> loop)
    : options_(options), loop_(std::move(loop)) {}

RosSimNode::~RosSimNode() = default;

absl::StatusOr<std::unique_ptr<RosSimNode>> RosSimNode::Create(const RosSimOptions& options) {
  absl::StatusOr<std::unique_ptr<RealtimeSimLoop>> loop = RealtimeSimLoop::Create(options.sim);
  if (!loop.ok()) return loop.status();
  return std::unique_ptr<RosSimNode>(new RosSimNode(options, *std::move(loop)));
}

// Fails clearly instead of roscpp's "retrying" forever when there is no master.
absl::Status RosSimNode::WaitForMaster() const {
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options_.master_timeout_s));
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
  cmd_sub_ =
      nh_->subscribe("cmd_vel", 1, &RosSimNode::OnTwist, this, ros::TransportHints().tcpNoDelay());
  scan_pub_ = nh_->advertise<sensor_msgs::LaserScan>("scan", 1);
  odom_pub_ = nh_->advertise<nav_msgs::Odometry>("odom", 1);
  if (options_.publish_goal) PublishGoal();
  std::printf(
      "mirage-ros-sim: world %d at %g Hz, %s sim; publishing %s %s%s%s, listening on %s\n",
      world().index, options_.sim.rate_hz,
      proto_convert::DescribeSimModel(options_.sim.sim_model).c_str(), scan_pub_.getTopic().c_str(),
      odom_pub_.getTopic().c_str(), options_.publish_goal ? " " : "",
      options_.publish_goal ? goal_pub_.getTopic().c_str() : "", cmd_sub_.getTopic().c_str());
  std::fflush(stdout);
  scan_.header.frame_id = options_.laser_frame;
  odom_.header.frame_id = options_.odom_frame;
  odom_.child_frame_id = options_.base_frame;
  return absl::OkStatus();
}

void RosSimNode::PublishReadings(const sim::Observation& obs) {
  const sim::EpisodeConfig& config = loop_->config();
  const ros::Time stamp = ros::Time::now();
  scan_.header.stamp = stamp;
  ScanToMessage(config.lidar, obs.ranges, &scan_);
  scan_.scan_time = static_cast<float>(config.control_period);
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
  loop_->Run([] { return ros::ok(); }, [] { ros::spinOnce(); },
             [this](const sim::Observation& obs) { PublishReadings(obs); });
  return loop_->Report("mirage-ros-sim");
}

void RosSimNode::Stop() { ros::requestShutdown(); }

}  // namespace mirage::robot_bridge
