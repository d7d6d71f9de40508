#include "core/planning/local_goal.h"

namespace mirage::planning {

std::vector<geometry::Vec2> PathAhead(const std::vector<geometry::Vec2>& path) {
  // Clamped first: a far point's square would overflow, and a point beyond the reach is never
  // nearer than one within it.
  std::vector<geometry::Vec2> ahead(path.size());
  size_t nearest = 0;
  for (size_t i = 0; i < path.size(); ++i) {
    ahead[i] = WithinReach(path[i]);
    if (ahead[i].SquaredNorm() < ahead[nearest].SquaredNorm()) nearest = i;
  }
  ahead.erase(ahead.begin(), ahead.begin() + static_cast<std::ptrdiff_t>(nearest));
  for (size_t i = 0; i < ahead.size(); ++i) {
    if (ahead[i].SquaredNorm() >= kPlanningReach * kPlanningReach * (1.0 - 1e-12)) {
      ahead.resize(i + 1);  // the path ends where it leaves the reach
      break;
    }
  }
  return ahead;
}

size_t LocalGoalIndex(const std::vector<geometry::Vec2>& path, double distance) {
  const double d2 = distance * distance;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i].SquaredNorm() > d2) return i;
  }
  return path.empty() ? 0 : path.size() - 1;
}

geometry::Vec2 LocalGoalDirection(const std::vector<geometry::Vec2>& path, geometry::Vec2 goal,
                                  double distance) {
  const geometry::Vec2 target = path.empty() ? goal : path[LocalGoalIndex(path, distance)];
  const double n = target.Norm();
  if (n < 1e-9) return {1.0, 0.0};
  return target * (1.0 / n);
}

}  // namespace mirage::planning
