#ifndef MIRAGE_CORE_GEOMETRY_LIDAR_SPEC_H_
#define MIRAGE_CORE_GEOMETRY_LIDAR_SPEC_H_

#include "absl/status/status.h"
#include "core/geometry/pose.h"

namespace mirage::geometry {

// A planar LiDAR's beam layout, as in sensor_msgs/LaserScan: beam i points at
// angle_min + i * angle_increment (radians, sensor frame, counter-clockwise from +x).
// Ranges are metres from the sensor origin. 'mount' is the sensor pose in the robot base frame.
struct LidarSpec {
  int beams = 720;
  double angle_min = -2.35619449;
  double angle_increment = 2.0 * 2.35619449 / 719.0;
  double range_min = 0.0;
  double range_max = 2.5;
  Pose2 mount;

  double BeamAngle(int i) const { return angle_min + angle_increment * i; }
  double AngleMax() const { return BeamAngle(beams - 1); }
  // Sensor pose in the world for a robot at 'robot' (world frame).
  Pose2 SensorPose(const Pose2& robot) const { return robot.Compose(mount); }
  // True when beam i and beam beams-1-i mirror each other across the robot's x axis, so a
  // scan can be flipped left-right (the flip augmentation needs it).
  bool IsMirrorSymmetric(double tolerance = 1e-9) const;
  // InvalidArgument with the reason unless the layout is usable (1 to 100000 beams, angle_min
  // within [-2 pi, 2 pi], an increment in [kMinAngleIncrement, 2 pi] - one beam too - coverage
  // within 2 pi, 0 <= range_min < range_max, a mount within kMaxMountOffset of the base and a
  // yaw within [-2 pi, 2 pi]).
  absl::Status Validate() const;
  static constexpr double kMinAngleIncrement = 1e-6;  // radians
  static constexpr double kMaxMountOffset = 100.0;    // metres

  // The Hokuyo UST-10LX of the Jackal (720 beams over 270 degrees), clipped at 'range_max'.
  static LidarSpec Ust10lx(double range_max = 2.5);
};

}  // namespace mirage::geometry

#endif  // MIRAGE_CORE_GEOMETRY_LIDAR_SPEC_H_
