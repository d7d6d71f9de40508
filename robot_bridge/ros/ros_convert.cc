#include "robot_bridge/ros/ros_convert.h"

#include <cmath>

namespace mirage::robot_bridge {

absl::Status ScanFromMessage(const sensor_msgs::LaserScan& msg, const geometry::Pose2& mount,
                             planning::Scan* out) {
  const LaserScanFields fields{msg.angle_min, msg.angle_max, msg.angle_increment, msg.range_min,
                               msg.range_max};
  return ScanFromFields(fields, msg.ranges.data(), msg.ranges.size(), mount, out);
}

void ScanToMessage(const geometry::LidarSpec& spec, const std::vector<float>& ranges,
                   sensor_msgs::LaserScan* msg) {
  msg->angle_min = static_cast<float>(spec.angle_min);
  msg->angle_max = static_cast<float>(spec.AngleMax());
  msg->angle_increment = static_cast<float>(spec.angle_increment);
  msg->time_increment = 0.0f;
  msg->scan_time = 0.0f;
  msg->range_min = static_cast<float>(spec.range_min);
  msg->range_max = static_cast<float>(spec.range_max);
  msg->ranges = ranges;
  msg->intensities.clear();
}

absl::Status OdometryFromMessage(const nav_msgs::Odometry& msg, geometry::Pose2* pose,
                                 robot::Twist* velocity) {
  const geometry_msgs::Point& p = msg.pose.pose.position;
  const geometry_msgs::Quaternion& q = msg.pose.pose.orientation;
  const geometry_msgs::Twist& t = msg.twist.twist;
  return OdometryFromFields({p.x, p.y, q.x, q.y, q.z, q.w, t.linear.x, t.angular.z}, pose,
                            velocity);
}

double YawFromQuaternion(const geometry_msgs::Quaternion& q) {
  return YawFromQuaternion(q.x, q.y, q.z, q.w);
}

geometry_msgs::Quaternion QuaternionFromYaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

}  // namespace mirage::robot_bridge
