#ifndef MIRAGE_CORE_SIM_LIDAR_SIMULATOR_H_
#define MIRAGE_CORE_SIM_LIDAR_SIMULATOR_H_

#include <vector>

#include "core/common/rng.h"
#include "core/geometry/beam_fan.h"
#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"

namespace mirage::sim {

// A planar LiDAR in a world of disc obstacles (the BARN cylinders): exact ray-circle ranges,
// then Gaussian noise of noise_std metres. A beam that hits nothing within range_max reads
// +infinity, as sensor_msgs/LaserScan reports "no return"; noisy ranges are kept within
// [range_min, range_max].
class LidarSimulator {
 public:
  LidarSimulator(const geometry::LidarSpec& spec, double noise_std);

  // The scan from a robot at 'robot' (world frame) into 'ranges' (spec.beams values).
  void Scan(const geometry::Pose2& robot, const std::vector<geometry::Circle>& obstacles,
            common::Rng& rng, std::vector<float>* ranges) const;

  const geometry::LidarSpec& spec() const { return spec_; }

 private:
  geometry::LidarSpec spec_;
  double noise_std_;
  geometry::BeamFan fan_;  // beams in the sensor frame (mount applied per scan)
};

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_LIDAR_SIMULATOR_H_
