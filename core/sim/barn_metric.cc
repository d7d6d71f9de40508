#include "core/sim/barn_metric.h"

#include <algorithm>

namespace mirage::sim {

double BarnScore(bool success, double time, double optimal_time, double low_clip) {
  if (!success || !(optimal_time > 0.0)) return 0.0;
  return optimal_time / std::clamp(time, low_clip * optimal_time, 8.0 * optimal_time);
}

bool Collides(const geometry::Footprint& footprint, const geometry::Pose2& pose,
              const std::vector<geometry::Circle>& obstacles) {
  const geometry::OrientedBox box = footprint.At(pose);
  const double reach = box.BoundingRadius();
  for (const geometry::Circle& c : obstacles) {
    const double r = reach + c.radius;
    if ((c.centre - box.centre).SquaredNorm() > r * r) continue;
    if (box.Distance(c.centre) <= c.radius) return true;
  }
  return false;
}

}  // namespace mirage::sim
