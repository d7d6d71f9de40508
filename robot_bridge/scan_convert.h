#ifndef MIRAGE_ROBOT_BRIDGE_SCAN_CONVERT_H_
#define MIRAGE_ROBOT_BRIDGE_SCAN_CONVERT_H_

// The ROS-free part of the ROS backends' conversions: a LaserScan's fields -> the core's Scan,
// an Odometry's -> pose and velocity, a quaternion's yaw, frame names. ROS 1 (robot_bridge/ros) and
// ROS 2 (robot_bridge/ros2) pass their messages' fields through these, so the two give the same
// scans bit for bit.

#include <cstddef>
#include <string>

#include "absl/status/status.h"
#include "core/geometry/pose.h"
#include "core/planning/planner.h"
#include "core/robot/unicycle.h"

namespace mirage::robot_bridge {

// A sensor_msgs/LaserScan's layout fields (float32 in both ROS versions).
struct LaserScanFields {
  float angle_min = 0.0f;
  float angle_max = 0.0f;
  float angle_increment = 0.0f;
  float range_min = 0.0f;
  float range_max = 0.0f;
};

// The scan of a LaserScan with 'n' 'ranges', with 'mount' (the laser's pose in the base frame)
// as the layout's mount. Beams = n; beam i is at angle_min + i * angle_increment, as the
// message defines it, in double precision:
// - when angle_max agrees with that (to 1e-5 rad: float32 rounding), the increment is
//   (angle_max - angle_min) / (beams - 1), so both ends are the message's own angles, and a
//   full circle that float rounding pushed past 2 pi by less than 1e-5 rad is trimmed to 2 pi;
// - otherwise (a driver whose angle_max means something else) the message's increment is kept.
// A clockwise scan (negative increment) is reversed into counter-clockwise order.
// Ranges follow REP 117: NaN (an invalid reading) and negative values become +inf (no return),
// -inf ("too close to measure") becomes range_min (an obstacle as close as the sensor sees);
// +inf and values outside [range_min, range_max] are kept (the Scan conventions apply).
// InvalidArgument for no ranges, more than 100000, non-finite angles or limits, a zero
// increment with several beams, or a layout LidarSpec::Validate refuses. 'out->ranges' keeps
// its allocation.
absl::Status ScanFromFields(const LaserScanFields& fields, const float* ranges, size_t n,
                            const geometry::Pose2& mount, planning::Scan* out);

// The fields of a nav_msgs/Odometry a planar robot uses: the pose's position and orientation,
// the twist's linear.x and angular.z (in the child frame, the base).
struct OdometryFields {
  double x = 0.0, y = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
  double v = 0.0, w = 0.0;
};

// The base's pose in the odometry frame (x, y, the quaternion's yaw) and its velocity (v, w).
// InvalidArgument for non-finite values or a zero quaternion.
absl::Status OdometryFromFields(const OdometryFields& fields, geometry::Pose2* pose,
                                robot::Twist* velocity);

// The yaw of quaternion (x, y, z, w), which need not be normalised, in (-pi, pi].
double YawFromQuaternion(double x, double y, double z, double w);

// Whether two frame ids name the same frame (a leading '/', tf1's style, is ignored).
bool SameFrame(const std::string& a, const std::string& b);

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_SCAN_CONVERT_H_
