#ifndef MIRAGE_ROBOT_BRIDGE_ROS_ROS_CONVERT_H_
#define MIRAGE_ROBOT_BRIDGE_ROS_ROS_CONVERT_H_

// Conversions between ROS 1 messages and Mirage's core types, for the ROS robot backend and the
// ROS-side simulator. Pure functions: no node, no master. Namespace mirage::robot_bridge (not
// mirage::robot_bridge::ros, which would hide ::ros inside the bridge).

#include <string>
#include <vector>

#include <geometry_msgs/Quaternion.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>

#include "absl/status/status.h"
#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"
#include "core/planning/planner.h"
#include "core/robot/unicycle.h"
#include "robot_bridge/scan_convert.h"  // SameFrame, YawFromQuaternion(x, y, z, w)

namespace mirage::robot_bridge {

// The scan of a sensor_msgs/LaserScan, with 'mount' (the laser's pose in the base frame) as
// the layout's mount: ScanFromFields (robot_bridge/scan_convert.h) of the message's fields - its
// angles, REP 117 and its errors.
absl::Status ScanFromMessage(const sensor_msgs::LaserScan& msg, const geometry::Pose2& mount,
                             planning::Scan* out);

// 'ranges' (metres, +inf for no return) in 'spec's layout as a LaserScan (angle_max =
// spec.AngleMax(); the mount is not carried: it belongs to tf or the receiver's settings).
// The header is left to the caller.
void ScanToMessage(const geometry::LidarSpec& spec, const std::vector<float>& ranges,
                   sensor_msgs::LaserScan* msg);

// The base's pose in the odometry frame (x, y, yaw of the quaternion) and its velocity (twist
// in the child frame, the base: linear.x, angular.z) of an Odometry message. InvalidArgument
// for non-finite values or a zero quaternion.
absl::Status OdometryFromMessage(const nav_msgs::Odometry& msg, geometry::Pose2* pose,
                                 robot::Twist* velocity);

// Yaw (rotation about z, radians in (-pi, pi]) of a quaternion; any length but zero.
double YawFromQuaternion(const geometry_msgs::Quaternion& q);
// The unit quaternion of a rotation by 'yaw' about z.
geometry_msgs::Quaternion QuaternionFromYaw(double yaw);

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_ROS_ROS_CONVERT_H_
