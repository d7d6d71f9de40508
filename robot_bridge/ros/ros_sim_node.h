#ifndef MIRAGE_ROBOT_BRIDGE_ROS_ROS_SIM_NODE_H_
#define MIRAGE_ROBOT_BRIDGE_ROS_ROS_SIM_NODE_H_

#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>

#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "robot_bridge/realtime_sim_loop.h"

namespace mirage::robot_bridge {

// How mirage-ros-sim runs (its flags).
struct RosSimOptions {
  RealtimeSimOptions sim;     // the world, rate, command timeout, seed, trajectory, model
  bool publish_goal = false;  // the world's goal, latched, on move_base_simple/goal
  double master_timeout_s = 10.0;
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string laser_frame = "laser";
};

// A simulated robot on the ROS side (mirage-ros-sim): a RealtimeSimLoop (a BARN world stepped
// in real time) behind scan / odom / cmd_vel, as a robot's drivers would be. Lifecycle:
//   Create  loads the world and checks the options; no ROS call.
//   Start   waits for the master (master_timeout_s), advertises and subscribes, publishes the
//           goal when asked, and prints the banner.
//   Run     every period: spin, step the episode with the held cmd_vel (the run's clock starts
//           at the first one), publish scan and odometry; until the episode ends or ROS shuts
//           down (Stop). Then prints the outcome and writes the trajectory.
// ros::init must have been called before Start.
class RosSimNode {
 public:
  // InvalidArgument or the world loader's error (the file named).
  static absl::StatusOr<std::unique_ptr<RosSimNode>> Create(const RosSimOptions& options);
  ~RosSimNode();

  // Unavailable when no master answered in time.
  absl::Status Start();
  // The trajectory file's error; OK otherwise. Call once, after Start.
  absl::Status Run();
  // Thread- and signal-safe: ros::requestShutdown (Run returns soon after).
  static void Stop();

  // After Run: 0 reached the goal, 2 collided, 3 timed out, 4 stopped before the end.
  int exit_code() const { return loop_->exit_code(); }

 private:
  RosSimNode(const RosSimOptions& options, std::unique_ptr<RealtimeSimLoop> loop);

  const sim::BarnWorld& world() const { return loop_->world(); }

  void OnTwist(const geometry_msgs::Twist::ConstPtr& msg);
  absl::Status WaitForMaster() const;
  void PublishGoal();
  // One period's messages: the episode's current observation as scan and odometry.
  void PublishReadings(const sim::Observation& obs);

  RosSimOptions options_;
  std::unique_ptr<RealtimeSimLoop> loop_;
  std::optional<ros::NodeHandle> nh_;  // made by Start, after the master answered
  ros::Subscriber cmd_sub_;
  ros::Publisher scan_pub_, odom_pub_, goal_pub_;
  sensor_msgs::LaserScan scan_;
  nav_msgs::Odometry odom_;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_ROS_ROS_SIM_NODE_H_
