// The local goal every planner steers for (LfH, HLSD and DWA share it), the path ahead and the
// planning reach.
#include "core/planning/local_goal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/rng.h"

namespace mirage::planning {
namespace {

using geometry::Vec2;

TEST(LocalGoalTest, TheFirstPointFartherThanTheDistanceElseTheEnd) {
  const std::vector<Vec2> path = {{0.5, 0.0}, {1.0, 0.0}, {1.5, 0.0}, {2.0, 0.5}};
  EXPECT_EQ(LocalGoalIndex(path, 1.2), 2u);
  EXPECT_EQ(LocalGoalIndex(path, 1.0), 2u);  // strictly farther: 1.0 itself is not
  EXPECT_EQ(LocalGoalIndex(path, 0.1), 0u);
  EXPECT_EQ(LocalGoalIndex(path, 5.0), 3u);  // none is: the path's end
  EXPECT_EQ(LocalGoalIndex({}, 1.0), 0u);
  const Vec2 d = LocalGoalDirection(path, {9.0, 9.0}, 5.0);
  EXPECT_NEAR(d.x, 2.0 / std::sqrt(4.25), 1e-12);
  EXPECT_NEAR(d.y, 0.5 / std::sqrt(4.25), 1e-12);
  const Vec2 g = LocalGoalDirection({}, {0.0, -3.0}, 1.5);  // no path: the goal
  EXPECT_NEAR(g.x, 0.0, 1e-12);
  EXPECT_NEAR(g.y, -1.0, 1e-12);
  const Vec2 here = LocalGoalDirection({}, {0.0, 0.0}, 1.5);  // at the robot: ahead
  EXPECT_EQ(here.x, 1.0);
  EXPECT_EQ(here.y, 0.0);
}

TEST(LocalGoalTest, ThePathAheadStartsNearestTheRobotAndEndsAtTheReach) {
  const std::vector<Vec2> path = {{-1.0, 0.0}, {0.1, 0.0}, {1.0, 0.0}, {2e3, 0.0}, {3e3, 0.0}};
  const std::vector<Vec2> ahead = PathAhead(path);
  ASSERT_EQ(ahead.size(), 3u);
  EXPECT_EQ(ahead[0].x, 0.1);
  EXPECT_NEAR(ahead[2].x, kPlanningReach, 1e-9);
}

// Property: for every finite goal, however large, the point within reach lies in the goal's
// direction (to rounding) and no farther than the reach.
TEST(LocalGoalTest, EveryFiniteGoalKeepsItsDirectionWithinTheReach) {
  common::Rng rng(3);
  const double big = std::numeric_limits<double>::max();
  for (int trial = 0; trial < 10000; ++trial) {
    const double scale = std::pow(10.0, rng.Uniform(-3.0, 308.0));
    const Vec2 goal{std::clamp(rng.Uniform(-1.0, 1.0) * scale, -big, big),
                    std::clamp(rng.Uniform(-1.0, 1.0) * scale, -big, big)};
    const Vec2 p = WithinReach(goal);
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
    ASSERT_LE(p.Norm(), kPlanningReach * (1.0 + 1e-12));
    const double angle = std::atan2(goal.y, goal.x);
    if (p.Norm() > 1e-9) {
      ASSERT_NEAR(std::remainder(std::atan2(p.y, p.x) - angle, 2.0 * M_PI), 0.0, 1e-9)
          << goal.x << ", " << goal.y;
    }
  }
}

}  // namespace
}  // namespace mirage::planning
