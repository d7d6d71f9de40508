#include "robot_bridge/ros2/ros2_convert.h"

#include <chrono>
#include <cmath>
#include <cstdint>

#include "robot_bridge/scan_convert.h"

namespace mirage::robot_bridge::ros2 {

absl::Status ScanFromMessage(const sensor_msgs_msg_dds__LaserScan_& msg,
                             const geometry::Pose2& mount, planning::Scan* out) {
  const LaserScanFields fields{msg.angle_min, msg.angle_max, msg.angle_increment, msg.range_min,
                               msg.range_max};
  return ScanFromFields(fields, msg.ranges._buffer, msg.ranges._length, mount, out);
}

absl::Status OdometryFromMessage(const nav_msgs_msg_dds__Odometry_& msg, geometry::Pose2* pose,
                                 robot::Twist* velocity) {
  const geometry_msgs_msg_dds__Point_& p = msg.pose.pose.position;
  const geometry_msgs_msg_dds__Quaternion_& q = msg.pose.pose.orientation;
  const geometry_msgs_msg_dds__Twist_& t = msg.twist.twist;
  return OdometryFromFields({p.x, p.y, q.x, q.y, q.z, q.w, t.linear.x, t.angular.z}, pose,
                            velocity);
}

void ScanToMessage(const geometry::LidarSpec& spec, const std::vector<float>& ranges,
                   sensor_msgs_msg_dds__LaserScan_* msg) {
  msg->angle_min = static_cast<float>(spec.angle_min);
  msg->angle_max = static_cast<float>(spec.AngleMax());
  msg->angle_increment = static_cast<float>(spec.angle_increment);
  msg->time_increment = 0.0f;
  msg->scan_time = 0.0f;
  msg->range_min = static_cast<float>(spec.range_min);
  msg->range_max = static_cast<float>(spec.range_max);
  msg->ranges._maximum = msg->ranges._length = static_cast<uint32_t>(ranges.size());
  msg->ranges._buffer = const_cast<float*>(ranges.data());
  msg->ranges._release = false;
  msg->intensities = {};
}

builtin_interfaces_msg_dds__Time_ StampNow() {
  const int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
  builtin_interfaces_msg_dds__Time_ t{};
  t.sec = static_cast<int32_t>(ns / 1000000000);
  t.nanosec = static_cast<uint32_t>(ns % 1000000000);
  return t;
}

geometry_msgs_msg_dds__Twist_ TwistMessage(const robot::Twist& cmd) {
  geometry_msgs_msg_dds__Twist_ t{};
  t.linear.x = cmd.v;
  t.angular.z = cmd.w;
  return t;
}

geometry_msgs_msg_dds__Quaternion_ QuaternionFromYaw(double yaw) {
  geometry_msgs_msg_dds__Quaternion_ q{};
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

}  // namespace mirage::robot_bridge::ros2
