#include "robot_bridge/ros2/ros2_convert.h"

#include <cmath>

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
