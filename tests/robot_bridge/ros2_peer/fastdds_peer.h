#ifndef MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_PEER_FASTDDS_PEER_H_
#define MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_PEER_FASTDDS_PEER_H_

// The Fast DDS side of the test peer (ros2_fastdds_peer.cc): one participant as a ROS 2 robot's
// (USER_DATA "enclave=/;"), with ROS 2's topic and type names and QoS, publishing scan, odom and
// goal_pose and listening on cmd_vel and goal_reached. DDS only: what the samples mean is the
// caller's (the callbacks run on Fast DDS's receive threads).

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/rtps/common/Time_t.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/geometry/lidar_spec.h"
#include "core/sim/episode.h"
#include "ros2_msgs.h"

namespace mirage::robot_bridge::ros2_peer {

struct FastDdsPeerOptions {
  uint32_t domain = 0;
  // DDS topic names (rt/...).
  std::string scan, odom, goal, cmd_vel, goal_reached;
  bool scan_reliable = false;    // scans RELIABLE instead of the sensor-data QoS
  bool latched_goal = false;     // goal_pose TRANSIENT_LOCAL KEEP_LAST 1 instead of VOLATILE
  bool cmd_vel_stamped = false;  // cmd_vel is TwistStamped (else Twist)
  std::string odom_frame = "odom", base_frame = "base_link", laser_frame = "laser";
  // Else a default participant QoS that keeps Fast DDS's built-in transports (every interface:
  // no profile, or one that isn't the default or doesn't replace them) is refused.
  bool allow_default_transport = false;
};

// A cmd_vel's six components, as they arrived.
struct CmdVel {
  double linear[3] = {0, 0, 0};
  double angular[3] = {0, 0, 0};
};

class FastDdsPeer {
 public:
  using OnCmdVel = std::function<void(const CmdVel&)>;
  // 'ours': the message carries the stamp of a goal this peer sent (the bridge echoes the goal
  // as it was received); a latched goal_reached of an earlier peer's goal is not ours.
  using OnGoalReached = std::function<void(double x, double y, bool ours)>;

  // Joins the domain with the factory's default participant QoS (the XML profile's, loaded
  // here) and creates the endpoints. FailedPrecondition for the built-in transports (see
  // allow_default_transport), Unavailable naming what Fast DDS refused.
  static absl::StatusOr<std::unique_ptr<FastDdsPeer>> Create(const FastDdsPeerOptions& options,
                                                             OnCmdVel on_cmd_vel,
                                                             OnGoalReached on_goal_reached);
  // delete_contained_entities, then delete_participant.
  ~FastDdsPeer();
  FastDdsPeer(const FastDdsPeer&) = delete;
  FastDdsPeer& operator=(const FastDdsPeer&) = delete;

  // Until the goal writer has matched readers and their count held still for 0.5 s (the
  // bridge has several goal readers): DeadlineExceeded after 'timeout', Cancelled when
  // 'keep_going' turns false.
  absl::Status WaitForGoalReader(std::chrono::milliseconds timeout,
                                 const std::function<bool()>& keep_going);

  // Frame odom_frame, orientation w = 1, stamped with the wall clock (the header and the
  // source timestamp alike), sent once. Our writer can see the bridge's readers match up to a
  // second before the bridge sees our writer (Cyclone learns late of a Fast DDS participant
  // that started first); the bridge's reliable reader then has it retransmitted.
  void PublishGoal(double x, double y);
  // 'ranges' in 'spec's layout (angle_max = spec.AngleMax()), frame laser_frame.
  void PublishScan(const geometry::LidarSpec& spec, const std::vector<float>& ranges,
                   double scan_time);
  // The pose (yaw as a quaternion about z) and velocity, odom_frame -> base_frame.
  void PublishOdometry(const sim::Observation& obs);

 private:
  class Listener;

  FastDdsPeer(const FastDdsPeerOptions& options, OnCmdVel on_cmd_vel,
              OnGoalReached on_goal_reached);
  absl::Status CreateEndpoints();

  const FastDdsPeerOptions options_;
  std::unique_ptr<Listener> cmd_listener_, reached_listener_;  // outlive the participant
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* scan_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* odom_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* goal_writer_ = nullptr;
  // Whether 'reached' carries the stamp of a goal PublishGoal sent.
  bool SentByUs(const geometry_msgs::msg::dds_::PoseStamped_& reached);

  std::mutex goal_mutex_;  // guards the three below
  std::optional<geometry_msgs::msg::dds_::PoseStamped_> goal_;
  eprosima::fastrtps::Time_t goal_time_;
  std::vector<eprosima::fastrtps::Time_t> sent_stamps_;
  sensor_msgs::msg::dds_::LaserScan_ scan_;  // reused: its ranges keep their allocation
  nav_msgs::msg::dds_::Odometry_ odom_;
};

}  // namespace mirage::robot_bridge::ros2_peer

#endif  // MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_PEER_FASTDDS_PEER_H_
