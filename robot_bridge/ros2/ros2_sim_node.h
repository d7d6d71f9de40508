#ifndef MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_SIM_NODE_H_
#define MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_SIM_NODE_H_

#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "robot_bridge/realtime_sim_loop.h"
#include "robot_bridge/ros2/dds_participant.h"
#include "ros2_msgs.h"

namespace mirage::robot_bridge {

// How mirage-ros2-sim runs (its flags).
struct Ros2SimOptions {
  RealtimeSimOptions sim;        // the world, rate, command timeout, seed, trajectory, model
  std::string ns = "/";          // the namespace of its topics (scan, odom, cmd_vel, goal_pose)
  int domain_id = -1;            // -1: $ROS_DOMAIN_ID, else 0
  bool publish_goal = false;     // the world's goal, latched (transient local), on goal_pose
  bool cmd_vel_stamped = false;  // cmd_vel is geometry_msgs/TwistStamped (else Twist)
  bool reliable_scan = false;    // scans RELIABLE (a simulator's default) instead of sensor data
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string laser_frame = "laser";
};

// A simulated robot on ROS 2 topics (mirage-ros2-sim): a RealtimeSimLoop behind scan (sensor
// data QoS: best effort), odom (reliable) and cmd_vel (reliable), on DDS as a ROS 2 robot's
// drivers would be. Lifecycle: Create (loads the world, checks the options; no DDS yet), Start
// (joins the domain, creates the endpoints, publishes the goal when asked, prints the banner),
// Run (until the run ends or Stop), then exit_code().
class Ros2SimNode {
 public:
  // InvalidArgument or the world loader's error (the file named).
  static absl::StatusOr<std::unique_ptr<Ros2SimNode>> Create(const Ros2SimOptions& options);
  ~Ros2SimNode();

  // Unavailable when DDS cannot start (Cyclone's reason).
  absl::Status Start();
  // The trajectory file's error; OK otherwise. Call once, after Start.
  absl::Status Run();
  // Async-signal-safe: Run returns within a period.
  static void Stop();

  // After Run: 0 reached the goal, 2 collided, 3 timed out, 4 stopped before the end.
  int exit_code() const { return loop_->exit_code(); }

 private:
  Ros2SimNode(const Ros2SimOptions& options, uint32_t domain,
              std::unique_ptr<RealtimeSimLoop> loop);

  absl::Status CreateEndpoints();
  void PublishGoal();
  void TakeCommands();
  void PublishReadings(const sim::Observation& obs);

  const Ros2SimOptions options_;
  const uint32_t domain_;
  std::unique_ptr<RealtimeSimLoop> loop_;
  std::optional<ros2::DdsParticipant> participant_;
  struct Names {
    std::string scan, odom, cmd_vel, goal;
  } names_;
  dds_entity_t scan_writer_ = 0, odom_writer_ = 0, goal_writer_ = 0, cmd_reader_ = 0;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_SIM_NODE_H_
