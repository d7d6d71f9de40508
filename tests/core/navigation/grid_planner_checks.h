#ifndef MIRAGE_TESTS_CORE_NAVIGATION_GRID_PLANNER_CHECKS_H_
#define MIRAGE_TESTS_CORE_NAVIGATION_GRID_PLANNER_CHECKS_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"
#include "core/navigation/occupancy_grid.h"

// What the grid planner's tests share: cylinders marked on a grid, a brute-force oracle of
// the lethal rule, and the checks on a plan's shape.
namespace mirage::testing {

inline constexpr double kCylinderRadius = 0.075;  // BARN

// Marks occupied every cell that contains a point of the circle's boundary: what a robot that
// had seen the cylinder from all sides would hold (the most cells a cylinder can occupy).
inline void MarkCircle(navigation::OccupancyGrid* grid, const geometry::Circle& c) {
  for (int k = 0; k < 720; ++k) {
    const double a = 2.0 * M_PI * k / 720.0;
    int ix, iy;
    if (grid->CellOf(c.centre + geometry::Vec2{std::cos(a), std::sin(a)} * c.radius, &ix, &iy)) {
      grid->SetLogOdds(ix, iy, 3.0);
    }
  }
}

inline void MarkCircles(navigation::OccupancyGrid* grid,
                        const std::vector<geometry::Circle>& circles) {
  for (const geometry::Circle& c : circles) MarkCircle(grid, c);
}

// The lethal rule of grid_planner.h, by brute force over the occupied cells.
class LethalOracle {
 public:
  LethalOracle(const navigation::OccupancyGrid& grid, double robot_radius)
      : grid_(grid), lethal_(static_cast<size_t>(grid.size()) * grid.size(), 0) {
    const int n = grid.size();
    const double limit = robot_radius - 0.5 * grid.resolution();
    const int reach = static_cast<int>(std::ceil(limit / grid.resolution())) + 1;
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) {
        if (!grid.Occupied(ix, iy)) continue;
        const geometry::Vec2 o = grid.CellCentre(ix, iy);
        for (int y = std::max(0, iy - reach); y <= std::min(n - 1, iy + reach); ++y) {
          for (int x = std::max(0, ix - reach); x <= std::min(n - 1, ix + reach); ++x) {
            if ((grid.CellCentre(x, y) - o).Norm() < limit - 1e-9 || (x == ix && y == iy)) {
              lethal_[y * n + x] = 1;
            }
          }
        }
      }
    }
  }
  bool CellLethal(int ix, int iy) const { return lethal_[iy * grid_.size() + ix] != 0; }
  // False outside the window.
  bool PointLethal(geometry::Vec2 p) const {
    int ix, iy;
    return grid_.CellOf(p, &ix, &iy) && CellLethal(ix, iy);
  }
  // Every point of the polyline, sampled every 5 mm, from index 'first' on.
  bool PathTouchesLethal(const std::vector<geometry::Vec2>& path, size_t first,
                         geometry::Vec2* where) const {
    for (size_t i = first; i < path.size(); ++i) {
      if (PointLethal(path[i])) {
        *where = path[i];
        return true;
      }
      if (i + 1 == path.size()) break;
      const geometry::Vec2 d = path[i + 1] - path[i];
      const int m = static_cast<int>(std::ceil(d.Norm() / 0.005));
      for (int k = 1; k < m; ++k) {
        const geometry::Vec2 p = path[i] + d * (static_cast<double>(k) / m);
        if (PointLethal(p)) {
          *where = p;
          return true;
        }
      }
    }
    return false;
  }
  // 4-connected reachability over non-lethal cells (what 8-connected moves that never cut a
  // lethal corner can reach).
  bool Reachable(geometry::Vec2 from, geometry::Vec2 to) const {
    const int n = grid_.size();
    int sx, sy, tx, ty;
    if (!grid_.CellOf(from, &sx, &sy) || !grid_.CellOf(to, &tx, &ty)) return false;
    if (CellLethal(sx, sy) || CellLethal(tx, ty)) return false;
    std::vector<uint8_t> lethal(static_cast<size_t>(n) * n), seen(lethal.size());
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) lethal[iy * n + ix] = CellLethal(ix, iy) ? 1 : 0;
    }
    std::deque<int> queue = {sy * n + sx};
    seen[sy * n + sx] = 1;
    while (!queue.empty()) {
      const int c = queue.front();
      queue.pop_front();
      if (c == ty * n + tx) return true;
      const int x = c % n, y = c / n;
      const int nbr[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& q : nbr) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= n || q[1] >= n) continue;
        const int k = q[1] * n + q[0];
        if (lethal[k] || seen[k]) continue;
        seen[k] = 1;
        queue.push_back(k);
      }
    }
    return false;
  }

 private:
  const navigation::OccupancyGrid& grid_;
  std::vector<uint8_t> lethal_;
};

inline double PathLength(const std::vector<geometry::Vec2>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).Norm();
  return length;
}

// Checks the shape every plan must have: from 'start' to 'goal', no step over path_spacing.
inline void ExpectWellFormed(const std::vector<geometry::Vec2>& path, geometry::Vec2 start,
                             geometry::Vec2 goal, double spacing) {
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(path.front().x, start.x, 1e-9);
  EXPECT_NEAR(path.front().y, start.y, 1e-9);
  EXPECT_NEAR(path.back().x, goal.x, 1e-9);
  EXPECT_NEAR(path.back().y, goal.y, 1e-9);
  for (size_t i = 1; i < path.size(); ++i) {
    ASSERT_LE((path[i] - path[i - 1]).Norm(), spacing + 1e-9) << i;
    ASSERT_GT((path[i] - path[i - 1]).Norm(), 0.0) << i;
  }
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_CORE_NAVIGATION_GRID_PLANNER_CHECKS_H_
