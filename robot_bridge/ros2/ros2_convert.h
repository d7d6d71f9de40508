#ifndef MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_CONVERT_H_
#define MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_CONVERT_H_

// Conversions between ROS 2 messages (as Cyclone DDS's idlc generates them from
// robot_bridge/ros2/idl/ros2_msgs.idl) and Mirage's core types, for the ROS 2 backend. Pure
// functions; the scan goes through the same ScanFromFields as ROS 1's, so both give the same
// scans bit for bit.

#include <vector>

#include "absl/status/status.h"
#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"
#include "core/planning/planner.h"
#include "core/robot/unicycle.h"
#include "ros2_msgs.h"

namespace mirage::robot_bridge::ros2 {

// The scan of a sensor_msgs/LaserScan: ScanFromFields (robot_bridge/scan_convert.h) of its
// fields - its angles, REP 117, its errors - with 'mount' as the layout's mount.
absl::Status ScanFromMessage(const sensor_msgs_msg_dds__LaserScan_& msg,
                             const geometry::Pose2& mount, planning::Scan* out);

// The base's pose in the odometry frame and its velocity of a nav_msgs/Odometry:
// OdometryFromFields (robot_bridge/scan_convert.h) of its fields, with its errors.
absl::Status OdometryFromMessage(const nav_msgs_msg_dds__Odometry_& msg, geometry::Pose2* pose,
                                 robot::Twist* velocity);

// 'ranges' (metres, +inf for no return) in 'spec's layout as a LaserScan, as ROS 1's
// ScanToMessage: angle_max = spec.AngleMax(), no intensities, the mount not carried. The
// message's ranges point into 'ranges' (not owned: keep it alive while the message is used).
// The header is left to the caller.
void ScanToMessage(const geometry::LidarSpec& spec, const std::vector<float>& ranges,
                   sensor_msgs_msg_dds__LaserScan_* msg);

// This machine's wall clock (CLOCK_REALTIME) as a ROS 2 Time, as rclcpp's system clock stamps.
builtin_interfaces_msg_dds__Time_ StampNow();

// A geometry_msgs/Twist commanding (v, w): linear.x and angular.z, the rest zero.
geometry_msgs_msg_dds__Twist_ TwistMessage(const robot::Twist& cmd);

// The unit quaternion of a rotation by 'yaw' about z.
geometry_msgs_msg_dds__Quaternion_ QuaternionFromYaw(double yaw);

}  // namespace mirage::robot_bridge::ros2

#endif  // MIRAGE_ROBOT_BRIDGE_ROS2_ROS2_CONVERT_H_
