#include "core/sim/lidar_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mirage::sim {
namespace {

// The layout with the mount at the sensor origin, so the fan's beams are in the sensor frame.
geometry::LidarSpec SensorFrame(geometry::LidarSpec spec) {
  spec.mount = geometry::Pose2{};
  return spec;
}

}  // namespace

LidarSimulator::LidarSimulator(const geometry::LidarSpec& spec, double noise_std)
    : spec_(spec), noise_std_(noise_std), fan_(SensorFrame(spec)) {}

void LidarSimulator::Scan(const geometry::Pose2& robot,
                          const std::vector<geometry::Circle>& obstacles, common::Rng& rng,
                          std::vector<float>* ranges) const {
  const geometry::Pose2 sensor = spec_.SensorPose(robot);
  std::vector<double> best(spec_.beams, std::numeric_limits<double>::infinity());
  double lo, hi;
  for (const geometry::Circle& world_circle : obstacles) {
    // The obstacle in the sensor frame; far ones cannot be seen.
    const geometry::Circle c{sensor.InverseTransform(world_circle.centre), world_circle.radius};
    if (c.centre.Norm() - c.radius > spec_.range_max) continue;
    auto visit = [&](int first, int last) {
      for (int i = first; i <= last; ++i)
        best[i] = std::min(best[i], geometry::RayCast(fan_.BeamRay(i), c));
    };
    if (fan_.CircleSector(c, &lo, &hi)) {
      fan_.ForBeamsInSector(lo, hi, visit);
    } else {
      visit(0, spec_.beams - 1);
    }
  }
  ranges->resize(spec_.beams);
  for (int i = 0; i < spec_.beams; ++i) {
    if (!(best[i] <= spec_.range_max)) {
      (*ranges)[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    const double noisy = best[i] + (noise_std_ > 0.0 ? noise_std_ * rng.Normal() : 0.0);
    (*ranges)[i] = static_cast<float>(std::clamp(noisy, spec_.range_min, spec_.range_max));
  }
}

}  // namespace mirage::sim
