#ifndef MIRAGE_CORE_SIM_BARN_METRIC_H_
#define MIRAGE_CORE_SIM_BARN_METRIC_H_

#include <vector>

#include "core/geometry/footprint.h"
#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"
#include "core/sim/robot_outline.h"

namespace mirage::sim {

// The BARN Challenge score of one run (data/barn/README.md):
// success * OT / clip(T, low * OT, 8 OT), with low = 2 (2024 rules, max 0.5) or 4 (2022-2023
// rules, max 0.25). 'time' is the traversal time T (seconds), 'optimal_time' OT.
double BarnScore(bool success, double time, double optimal_time, double low_clip);

// True when the footprint placed at 'pose' touches any disc (closed sets: contact counts).
// A run's collisions are checked with the robot's whole outline (sim/robot_outline.h).
bool Collides(const geometry::Footprint& footprint, const geometry::Pose2& pose,
              const std::vector<geometry::Circle>& obstacles);

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_BARN_METRIC_H_
