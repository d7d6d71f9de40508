#ifndef MIRAGE_TESTS_CORE_PLANNING_DWA_TEST_INPUTS_H_
#define MIRAGE_TESTS_CORE_PLANNING_DWA_TEST_INPUTS_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"

namespace mirage::testing {

// The LiDAR of the DWA tests: a UST-10LX layout reaching 30 m.
inline geometry::LidarSpec Lidar() { return geometry::LidarSpec::Ust10lx(30.0); }

// A straight path from the robot to 'goal', a point every 'step' metres.
inline std::vector<geometry::Vec2> StraightPath(geometry::Vec2 goal, double step = 0.1) {
  std::vector<geometry::Vec2> path;
  const double length = goal.Norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
  for (int i = 0; i <= n; ++i) path.push_back(goal * (static_cast<double>(i) / n));
  return path;
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_CORE_PLANNING_DWA_TEST_INPUTS_H_
