#include "core/navigation/grid_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/geometry/shapes.h"
#include "tests/core/navigation/grid_planner_checks.h"

namespace mirage::navigation {
namespace {

using geometry::Circle;
using geometry::Vec2;
using testing::ExpectWellFormed;
using ::testing::HasSubstr;
using testing::kCylinderRadius;
using testing::LethalOracle;
using testing::MarkCircle;
using testing::MarkCircles;
using testing::PathLength;

TEST(GridPlannerConfigTest, DefaultsAreValid) { EXPECT_TRUE(GridPlannerConfig{}.Validate().ok()); }

TEST(GridPlannerConfigTest, EachBadFieldIsNamed) {
  struct Case {
    const char* field;
    std::function<void(GridPlannerConfig&)> spoil;
  };
  const std::vector<Case> cases = {
      {"robot_radius", [](GridPlannerConfig& c) { c.robot_radius = 0.0; }},
      {"robot_radius", [](GridPlannerConfig& c) { c.robot_radius = std::nan(""); }},
      {"inflation_radius", [](GridPlannerConfig& c) { c.inflation_radius = 0.1; }},
      {"inflation_weight", [](GridPlannerConfig& c) { c.inflation_weight = -1.0; }},
      {"unknown_cost", [](GridPlannerConfig& c) { c.unknown_cost = -0.5; }},
      {"path_spacing", [](GridPlannerConfig& c) { c.path_spacing = 0.0; }},
      {"path_spacing",
       [](GridPlannerConfig& c) { c.path_spacing = std::numeric_limits<double>::infinity(); }},
  };
  for (const Case& c : cases) {
    GridPlannerConfig config;
    c.spoil(config);
    const absl::Status status = config.Validate();
    EXPECT_TRUE(absl::IsInvalidArgument(status)) << c.field;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.field));
  }
}

TEST(GridPlannerTest, StraightLineInAnEmptyGrid) {
  OccupancyGrid grid(GridConfig{});
  GridPlanner planner{GridPlannerConfig{}};
  const Vec2 start{0.01, 0.02}, goal{3.0, 1.0};
  absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, start, goal);
  ASSERT_TRUE(path.ok()) << path.status();
  ExpectWellFormed(*path, start, goal, 0.05);
  EXPECT_NEAR(PathLength(*path), (goal - start).Norm(), 0.01);
  for (const Vec2& p : *path) {  // on the straight line
    EXPECT_LT(std::abs((p - start).Cross(goal - start)) / (goal - start).Norm(), 0.02);
  }
}

TEST(GridPlannerTest, StartAndGoalInTheSameCell) {
  OccupancyGrid grid(GridConfig{});
  GridPlanner planner{GridPlannerConfig{}};
  absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, {0.01, 0.01}, {0.02, 0.03});
  ASSERT_TRUE(path.ok()) << path.status();
  ExpectWellFormed(*path, {0.01, 0.01}, {0.02, 0.03}, 0.05);
}

TEST(GridPlannerTest, KeepsToTheMiddleOfACorridor) {
  // Walls at y = +-0.6 for x in [-2, 2]; start and goal off-centre at y = 0.3.
  OccupancyGrid grid(GridConfig{});
  for (double x = -2.0; x <= 2.0; x += 0.01) {
    for (double y : {-0.6, 0.6}) {
      int ix, iy;
      ASSERT_TRUE(grid.CellOf({x, y}, &ix, &iy));
      grid.SetLogOdds(ix, iy, 3.0);
    }
  }
  const Vec2 start{-3.0, 0.3}, goal{3.0, 0.3};
  GridPlanner centred{GridPlannerConfig{}};
  absl::StatusOr<std::vector<Vec2>> path = centred.Plan(grid, start, goal);
  ASSERT_TRUE(path.ok()) << path.status();
  double worst = 0.0;
  for (const Vec2& p : *path) {
    if (std::abs(p.x) < 1.0) worst = std::max(worst, std::abs(p.y));
  }
  EXPECT_LT(worst, 0.06);
  // Without inflation the shortest path stays on the straight line y = 0.3.
  GridPlannerConfig flat;
  flat.inflation_weight = 0.0;
  absl::StatusOr<std::vector<Vec2>> shortest = GridPlanner(flat).Plan(grid, start, goal);
  ASSERT_TRUE(shortest.ok()) << shortest.status();
  for (const Vec2& p : *shortest) EXPECT_NEAR(p.y, 0.3, 0.03);
  EXPECT_LT(PathLength(*shortest), PathLength(*path));
}

TEST(GridPlannerTest, EnclosedGoalOrStartIsNotFound) {
  OccupancyGrid grid(GridConfig{});
  MarkCircle(&grid, {{2.0, 0.0}, 0.8});  // a closed ring of occupied cells
  GridPlanner planner{GridPlannerConfig{}};
  absl::StatusOr<std::vector<Vec2>> in = planner.Plan(grid, {-2.0, 0.0}, {2.0, 0.0});
  EXPECT_TRUE(absl::IsNotFound(in.status())) << in.status();
  absl::StatusOr<std::vector<Vec2>> out = planner.Plan(grid, {2.0, 0.0}, {-2.0, 0.0});
  EXPECT_TRUE(absl::IsNotFound(out.status())) << out.status();
  // Also for a goal outside the window: the robot cannot get out.
  absl::StatusOr<std::vector<Vec2>> far = planner.Plan(grid, {2.0, 0.0}, {50.0, 0.0});
  EXPECT_TRUE(absl::IsNotFound(far.status())) << far.status();
  // The same planner still plans once the ring is gone.
  grid.Clear();
  EXPECT_TRUE(planner.Plan(grid, {-2.0, 0.0}, {2.0, 0.0}).ok());
}

TEST(GridPlannerTest, GoalInLethalSpaceIsNotFound) {
  OccupancyGrid grid(GridConfig{});
  MarkCircle(&grid, {{1.0, 0.0}, kCylinderRadius});
  GridPlanner planner{GridPlannerConfig{}};
  absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, {-1.0, 0.0}, {1.0, 0.2});
  EXPECT_TRUE(absl::IsNotFound(path.status())) << path.status();
}

TEST(GridPlannerTest, LethalStartIsLeftAndNeverReentered) {
  OccupancyGrid grid(GridConfig{});
  const std::vector<Circle> circles = {{{0.0, -0.15}, kCylinderRadius},
                                       {{0.15, -0.15}, kCylinderRadius},
                                       {{1.0, 1.2}, kCylinderRadius}};
  MarkCircles(&grid, circles);
  GridPlannerConfig config;
  const LethalOracle oracle(grid, config.robot_radius);
  const Vec2 start{0.05, 0.0}, goal{0.5, 3.0};
  ASSERT_TRUE(oracle.PointLethal(start));
  GridPlanner planner(config);
  absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, start, goal);
  ASSERT_TRUE(path.ok()) << path.status();
  ExpectWellFormed(*path, start, goal, config.path_spacing);
  size_t first_free = 0;
  while (first_free < path->size() && oracle.PointLethal((*path)[first_free])) ++first_free;
  ASSERT_LT(first_free, path->size());
  // It leaves by the cheapest way: away from the cylinders below, within a few cells.
  EXPECT_LT(first_free, 8u);
  EXPECT_GT((*path)[first_free].y, start.y);
  Vec2 where;
  EXPECT_FALSE(oracle.PathTouchesLethal(*path, first_free, &where)) << where.x << ", " << where.y;
}

TEST(GridPlannerTest, GoalOutsideTheWindowIsReachedThroughTheFacingEdge) {
  GridConfig grid_config;
  grid_config.size_cells = 200;  // [-5, 5) on both axes
  OccupancyGrid grid(grid_config);
  // A wall across the direct line, so the path inside the window must bend round it.
  for (double y = -2.0; y <= 2.0; y += 0.01) {
    int ix, iy;
    ASSERT_TRUE(grid.CellOf({2.0, y}, &ix, &iy));
    grid.SetLogOdds(ix, iy, 3.0);
  }
  GridPlannerConfig config;
  const LethalOracle oracle(grid, config.robot_radius);
  for (const Vec2 goal : {Vec2{30.0, 1.0}, Vec2{-20.0, -3.0}, Vec2{25.0, 25.0}}) {
    GridPlanner planner(config);
    const Vec2 start{0.01, 0.02};
    absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, start, goal);
    ASSERT_TRUE(path.ok()) << path.status();
    ExpectWellFormed(*path, start, goal, config.path_spacing);
    Vec2 where;
    EXPECT_FALSE(oracle.PathTouchesLethal(*path, 0, &where)) << where.x << ", " << where.y;
    // The last point in the window is on an edge that faces the goal; the rest is straight.
    size_t exit = 0;
    for (size_t i = 0; i < path->size(); ++i) {
      int ix, iy;
      if (grid.CellOf((*path)[i], &ix, &iy)) exit = i;
    }
    const Vec2 e = (*path)[exit];
    const bool on_facing_edge = (goal.x > 5.0 && e.x > 4.9) || (goal.x < -5.0 && e.x < -4.9) ||
                                (goal.y > 5.0 && e.y > 4.9) || (goal.y < -5.0 && e.y < -4.9);
    EXPECT_TRUE(on_facing_edge) << goal.x << " " << goal.y << ": " << e.x << ", " << e.y;
    for (size_t i = exit + 1; i < path->size(); ++i) {
      const double off = std::abs(((*path)[i] - e).Cross(goal - e)) / (goal - e).Norm();
      EXPECT_LT(off, 1e-6);
    }
    // Within reason of the best: the grid path plus the straight tail.
    EXPECT_LT(PathLength(*path), (goal - start).Norm() + 3.0);
  }
}

TEST(GridPlannerTest, UnknownCostPrefersKnownFreeSpace) {
  OccupancyGrid grid(GridConfig{});
  // A strip of known free cells at y in [0.5, 0.6], the rest unknown.
  for (double x = -0.5; x <= 4.5; x += 0.05) {
    for (double y = 0.5; y <= 0.6; y += 0.05) {
      int ix, iy;
      ASSERT_TRUE(grid.CellOf({x, y}, &ix, &iy));
      grid.SetLogOdds(ix, iy, -1.0);
    }
  }
  const Vec2 start{0.01, 0.01}, goal{4.01, 0.01};
  absl::StatusOr<std::vector<Vec2>> free_path =
      GridPlanner{GridPlannerConfig{}}.Plan(grid, start, goal);
  ASSERT_TRUE(free_path.ok());
  double max_y = 0.0;
  for (const Vec2& p : *free_path) max_y = std::max(max_y, p.y);
  EXPECT_LT(max_y, 0.05);
  GridPlannerConfig cautious;
  cautious.unknown_cost = 5.0;
  absl::StatusOr<std::vector<Vec2>> known_path = GridPlanner(cautious).Plan(grid, start, goal);
  ASSERT_TRUE(known_path.ok());
  max_y = 0.0;
  for (const Vec2& p : *known_path) max_y = std::max(max_y, p.y);
  EXPECT_GT(max_y, 0.45);
}

TEST(GridPlannerTest, BlockedSeesNewLethalCellsWithinTheLookaheadOnly) {
  OccupancyGrid grid(GridConfig{});
  GridPlanner planner{GridPlannerConfig{}};
  absl::StatusOr<std::vector<Vec2>> path = planner.Plan(grid, {0.01, 0.01}, {4.01, 0.01});
  ASSERT_TRUE(path.ok());
  EXPECT_FALSE(planner.Blocked(grid, *path, 2.0));
  // 0.35 m beside the path: not lethal (0.195 m), so not a block.
  OccupancyGrid beside = grid;
  MarkCircle(&beside, {{1.0, 0.45}, kCylinderRadius});
  EXPECT_FALSE(planner.Blocked(beside, *path, 2.0));
  // 0.15 m beside it at 1 m ahead: blocked with a 2 m lookahead, not with 0.5 m.
  OccupancyGrid near = grid;
  MarkCircle(&near, {{1.0, 0.2}, kCylinderRadius});
  EXPECT_TRUE(planner.Blocked(near, *path, 2.0));
  EXPECT_FALSE(planner.Blocked(near, *path, 0.5));
  // 3 m ahead: beyond the lookahead.
  OccupancyGrid far = grid;
  MarkCircle(&far, {{3.0, 0.0}, kCylinderRadius});
  EXPECT_FALSE(planner.Blocked(far, *path, 2.0));
  EXPECT_TRUE(planner.Blocked(far, *path, 3.5));
  // An obstacle at the robot itself (the path leaves lethal space) is not a block...
  OccupancyGrid at_start = grid;
  MarkCircle(&at_start, {{0.0, -0.15}, kCylinderRadius});
  EXPECT_FALSE(planner.Blocked(at_start, *path, 2.0));
  // ...but one further on still is.
  MarkCircle(&at_start, {{1.5, 0.0}, kCylinderRadius});
  EXPECT_TRUE(planner.Blocked(at_start, *path, 2.0));
  // Lethal() agrees with Blocked's rule.
  int ix, iy;
  ASSERT_TRUE(near.CellOf({1.0, 0.0}, &ix, &iy));
  EXPECT_TRUE(planner.Lethal(near, ix, iy));
  EXPECT_FALSE(planner.Lethal(grid, ix, iy));
}

TEST(GridPlannerTest, OnePlannerServesGridsOfDifferentSizesAndRepeatsItself) {
  GridConfig small_config;
  small_config.size_cells = 120;
  OccupancyGrid small(small_config), large(GridConfig{});
  const std::vector<Circle> circles = {
      {{1.0, 0.0}, kCylinderRadius}, {{1.5, 0.3}, kCylinderRadius}, {{2.0, -0.2}, kCylinderRadius}};
  MarkCircles(&small, circles);
  MarkCircles(&large, circles);
  GridPlanner planner{GridPlannerConfig{}};
  const Vec2 start{0.01, 0.01}, goal{2.8, 0.1};
  absl::StatusOr<std::vector<Vec2>> a = planner.Plan(small, start, goal);
  absl::StatusOr<std::vector<Vec2>> b = planner.Plan(large, start, goal);
  std::vector<Vec2> c;
  ASSERT_TRUE(planner.Plan(small, start, goal, &c).ok());
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ((*a)[i].x, c[i].x);
    EXPECT_EQ((*a)[i].y, c[i].y);
  }
  EXPECT_NEAR(PathLength(*a), PathLength(*b), 1e-6);  // same obstacles, same path
}

TEST(GridPlannerTest, BadRequestsAreInvalidArgument) {
  OccupancyGrid grid(GridConfig{});
  GridPlanner planner{GridPlannerConfig{}};
  std::vector<Vec2> path = {{1.0, 1.0}};
  EXPECT_TRUE(absl::IsInvalidArgument(planner.Plan(grid, {50.0, 0.0}, {0.0, 0.0}, &path)));
  EXPECT_TRUE(path.empty());
  EXPECT_TRUE(
      absl::IsInvalidArgument(planner.Plan(grid, {0.0, 0.0}, {std::nan(""), 0.0}).status()));
  GridPlannerConfig huge;
  huge.inflation_radius = 10.0;  // 200 cells of 5 cm
  EXPECT_TRUE(
      absl::IsInvalidArgument(GridPlanner(huge).Plan(grid, {0.0, 0.0}, {1.0, 0.0}).status()));
}

}  // namespace
}  // namespace mirage::navigation
