// The grid planner's clearance guarantee: random cylinder fields against a brute-force oracle
// of the lethal rule, and BARN gaps at every alignment of the grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/common/rng.h"
#include "core/geometry/shapes.h"
#include "core/navigation/grid_planner.h"
#include "tests/core/navigation/grid_planner_checks.h"

namespace mirage::navigation {
namespace {

using geometry::Circle;
using geometry::Vec2;
using testing::ExpectWellFormed;
using testing::kCylinderRadius;
using testing::LethalOracle;
using testing::MarkCircle;
using testing::MarkCircles;
using testing::PathLength;

constexpr double kSpacing = 0.15;  // BARN cell

// Smallest distance from the polyline's points to the circles' surfaces.
double Clearance(const std::vector<Vec2>& path, const std::vector<Circle>& circles) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& p : path) {
    for (const Circle& c : circles) best = std::min(best, (p - c.centre).Norm() - c.radius);
  }
  return best;
}

// The clearance the lethal rule guarantees (grid_planner.h): the smallest distance between the
// squares of an occupied cell and a cell whose centre is at least robot_radius - resolution / 2
// from it (0.141 m with the defaults).
double GuaranteedClearance(double robot_radius, double resolution) {
  const double limit = robot_radius - 0.5 * resolution;
  double best = std::numeric_limits<double>::infinity();
  for (int dx = 0; dx <= 20; ++dx) {
    for (int dy = 0; dy <= 20; ++dy) {
      if (std::sqrt(dx * dx + dy * dy) * resolution < limit) continue;
      const double gx = std::max(0, dx - 1), gy = std::max(0, dy - 1);
      best = std::min(best, resolution * std::sqrt(gx * gx + gy * gy));
    }
  }
  return best;
}

TEST(GridPlannerTest, GuaranteedClearanceOfTheDefaults) {
  EXPECT_NEAR(GuaranteedClearance(0.22, 0.05), 0.05 * std::sqrt(8.0), 1e-12);
}

TEST(GridPlannerTest, RandomFieldsNeverPutThePathOnLethalCellsAndFindEveryReachableGoal) {
  GridConfig grid_config;
  grid_config.size_cells = 160;  // 8 m
  GridPlannerConfig config;
  int found = 0, not_found = 0;
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    common::Rng rng(seed);
    OccupancyGrid grid(grid_config);
    std::vector<Circle> circles;
    const int count = static_cast<int>(rng.UniformInt(60, 260));
    for (int k = 0; k < count; ++k) {
      circles.push_back({{rng.Uniform(-3.8, 3.8), rng.Uniform(-3.8, 3.8)}, kCylinderRadius});
    }
    MarkCircles(&grid, circles);
    const LethalOracle oracle(grid, config.robot_radius);
    Vec2 start, goal;
    do {
      start = {rng.Uniform(-3.5, -2.0), rng.Uniform(-3.5, 3.5)};
    } while (oracle.PointLethal(start));
    do {
      goal = {rng.Uniform(2.0, 3.5), rng.Uniform(-3.5, 3.5)};
    } while (oracle.PointLethal(goal));
    GridPlanner planner(config);
    absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, start, goal);
    const bool reachable = oracle.Reachable(start, goal);
    ASSERT_EQ(path.ok(), reachable) << "seed " << seed << " " << path.status();
    if (!path.ok()) {
      EXPECT_TRUE(absl::IsNotFound(path.status()));
      ++not_found;
      continue;
    }
    ++found;
    ExpectWellFormed(*path, start, goal, config.path_spacing);
    Vec2 where;
    EXPECT_FALSE(oracle.PathTouchesLethal(*path, 0, &where))
        << "seed " << seed << " at " << where.x << ", " << where.y;
    EXPECT_GE(Clearance(*path, circles),
              GuaranteedClearance(config.robot_radius, grid.resolution()) - 1e-9)
        << seed;
  }
  EXPECT_GT(found, 12);
  EXPECT_GT(not_found, 0);  // the field densities cover both outcomes
}

// A wall of touching BARN cylinders along y = 0 across the whole window with one gap of
// 'gap_cells' BARN cells (free cylinder slots) centred near x = 0; the grid is offset from the
// cylinders by (ox, oy) metres.
std::vector<Circle> WallWithGap(int gap_cells, double ox, double oy) {
  std::vector<Circle> circles;
  for (int k = -40; k <= 40; ++k) {
    if (k >= 0 && k < gap_cells) continue;
    circles.push_back({{ox + kSpacing * k, oy}, kCylinderRadius});
  }
  return circles;
}

TEST(GridPlannerTest, ThreeCellBarnGapIsOpenAtEveryGridAlignment) {
  GridConfig grid_config;
  grid_config.size_cells = 160;
  GridPlannerConfig config;  // robot_radius 0.22, resolution 0.05
  for (double ox = 0.0; ox < 0.05; ox += 0.00625) {
    for (double oy = 0.0; oy < 0.05; oy += 0.00625) {
      OccupancyGrid grid(grid_config);
      const std::vector<Circle> wall = WallWithGap(3, ox, oy);
      MarkCircles(&grid, wall);
      GridPlanner planner(config);
      const double gap_x = ox + kSpacing;  // the middle free slot
      const Vec2 start{gap_x + 1.0, oy - 2.0}, goal{gap_x - 1.2, oy + 2.5};
      absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, start, goal);
      ASSERT_TRUE(path.ok()) << ox << " " << oy << " " << path.status();
      ExpectWellFormed(*path, start, goal, config.path_spacing);
      const LethalOracle oracle(grid, config.robot_radius);
      Vec2 where;
      EXPECT_FALSE(oracle.PathTouchesLethal(*path, 0, &where)) << where.x << ", " << where.y;
      // Through the gap: where it crosses the wall's line it is within a cell of the middle.
      for (size_t i = 1; i < path->size(); ++i) {
        if (((*path)[i - 1].y - oy) * ((*path)[i].y - oy) <= 0.0) {
          EXPECT_NEAR((*path)[i].x, gap_x, 0.05) << ox << " " << oy;
        }
      }
      // Along the axes the guarantee is 3 cells (0.15 m); in the gap's middle it is more.
      EXPECT_GE(Clearance(*path, wall), 0.15);
    }
  }
}

TEST(GridPlannerTest, TwoCellBarnGapIsClosed) {
  GridConfig grid_config;
  grid_config.size_cells = 160;
  for (double ox = 0.0; ox < 0.05; ox += 0.0125) {
    for (double oy = 0.0; oy < 0.05; oy += 0.0125) {
      OccupancyGrid grid(grid_config);
      MarkCircles(&grid, WallWithGap(2, ox, oy));
      GridPlanner planner{GridPlannerConfig{}};
      absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, {ox, oy - 2.0}, {ox, oy + 2.0});
      EXPECT_TRUE(absl::IsNotFound(path.status())) << ox << " " << oy << " " << path.status();
    }
  }
}

}  // namespace
}  // namespace mirage::navigation
