// The optimality property of both hallucination techniques (docs/hallucination.md): in the
// hallucinated world the recorded plan is collision-free and no path from c_c to c_g is
// shorter, checked by a shortest-path search on a fine C-space grid with the robot as a disc
// of the footprint's half width.
#include <cmath>

#include <gtest/gtest.h>

#include "core/common/rng.h"
#include "core/hallucination/hallucinator.h"
#include "tests/support/cspace_search.h"
#include "tests/support/test_plans.h"

namespace mirage::hallucination {
namespace {

using geometry::Vec2;

constexpr double kResolution = 0.01;  // metres per C-space cell

// Grid bounds: the plan's bounding box with room for detours.
testing::CSpaceGrid GridAround(const Plan& plan, double margin) {
  Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
  for (const auto& p : plan.poses) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  return testing::CSpaceGrid(lo - Vec2{margin, margin}, hi + Vec2{margin, margin}, kResolution);
}

double TotalTurning(const Plan& plan) {
  double turn = 0.0;
  for (size_t i = 1; i < plan.poses.size(); ++i) {
    turn += std::abs(geometry::NormalizeAngle(plan.poses[i].yaw - plan.poses[i - 1].yaw));
  }
  return turn;
}

// How much shorter than the plan a correct search may still come out: a disc 'shrink' smaller
// than the half width may cut every turn by 'shrink' per radian, plus a few cells at the ends.
double Slack(const Plan& plan, double shrink) {
  return shrink * TotalTurning(plan) + 3.0 * kResolution + 0.005 * plan.Length();
}

class OptimalityTest : public ::testing::Test {
 protected:
  OptimalityTest() {
    config_.technique = data::Technique::kMinimal;
    half_width_ = config_.footprint.HalfWidth();
  }
  HallucinationConfig config_;
  double half_width_;
};

TEST_F(OptimalityTest, MostConstrainedOnlyPathIsThePlan) {
  common::Rng rng(21);
  Hallucinator h(config_);
  HallucinatedScan scan;
  const double shrink = 0.02;
  for (int trial = 0; trial < 6; ++trial) {
    const Plan plan = testing::DrivePlan(testing::RandomArcs(rng, 2.5, 0.4, 2.0));
    h.MostConstrained(plan, &scan);
    testing::CSpaceGrid grid = GridAround(plan, 0.6);
    grid.AddOutside(scan.swept);
    grid.Inflate(half_width_ - shrink);
    const double length =
        grid.ShortestPath(plan.poses.front().Position(), plan.poses.back().Position());
    ASSERT_TRUE(std::isfinite(length)) << "trial " << trial << ": the plan itself is blocked";
    EXPECT_GE(length, plan.Length() - Slack(plan, shrink)) << "trial " << trial;
    // The corridor is a few cells wide: grid moves overestimate by at most ~8%.
    EXPECT_LE(length, 1.08 * plan.Length() + 0.03) << "trial " << trial;
  }
}

TEST_F(OptimalityTest, MinimalSetWithSampledObstaclesKeepsThePlanOptimal) {
  common::Rng rng(22);
  Hallucinator h(config_);
  HallucinatedScan scan;
  const geometry::BeamFan fan(config_.lidar);
  const double shrink = 0.01;
  std::vector<float> sampled(static_cast<size_t>(config_.lidar.beams) * 2);
  int shortcuts_without_set = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const Plan plan = testing::DrivePlan(testing::RandomArcs(rng, 2.5, 0.4, 2.0));
    h.Minimal(plan, &scan);
    h.SampleScans(scan, plan.velocity, 2, rng, sampled.data());
    const Vec2 start = plan.poses.front().Position(), goal = plan.poses.back().Position();
    for (int k = 0; k < 2; ++k) {
      // The hallucinated world: the minimal set plus obstacle points at the sampled ranges.
      std::vector<Vec2> points;
      for (int i = 0; i < fan.beams(); ++i) {
        const float r = sampled[static_cast<size_t>(k) * fan.beams() + i];
        if (r >= config_.lidar.range_max) continue;
        const geometry::Ray ray = fan.BeamRay(i);
        points.push_back(ray.origin + ray.direction * r);
      }
      // The plan stays collision-free, exactly: every pose keeps the half width clear.
      for (const auto& pose : plan.poses) {
        const Vec2 c = pose.Position();
        for (const Vec2& p : points) ASSERT_GE((p - c).Norm(), half_width_ - 1e-5);
        for (const auto& w : scan.minimal.walls) {
          ASSERT_GE(geometry::PointSegmentDistance(c, w), half_width_ - 1e-6);
        }
        for (const auto& o : scan.minimal.points) {
          ASSERT_GE((o.centre - c).Norm() - o.radius, half_width_ - 1e-6);
        }
      }
      testing::CSpaceGrid grid = GridAround(plan, 1.5);
      for (const auto& w : scan.minimal.walls) grid.AddSegment(w);
      for (const auto& o : scan.minimal.points) grid.AddCircle(o);
      for (const Vec2& p : points) grid.AddPoint(p);
      grid.Inflate(half_width_ - shrink);
      const double length = grid.ShortestPath(start, goal);
      ASSERT_TRUE(std::isfinite(length)) << "trial " << trial << ": the plan itself is blocked";
      EXPECT_GE(length, plan.Length() - Slack(plan, shrink))
          << "trial " << trial << " scan " << k << ": a shortcut of " << plan.Length() - length
          << " m exists";
    }
    // Control: with no obstacles at all the chord is a real shortcut for any curved plan, so
    // the check above is not vacuous.
    if ((goal - start).Norm() < plan.Length() - Slack(plan, shrink) - 0.02) {
      ++shortcuts_without_set;
    }
  }
  EXPECT_GE(shortcuts_without_set, 4);
}

TEST_F(OptimalityTest, ObstaclePointsAloneLeaveShortcuts) {
  // Why the minimal set itself is part of the hallucinated world: a U-turn seen from its start
  // leaves the inside of the turn unobserved, and without the set the search cuts across it.
  Hallucinator h(config_);
  HallucinatedScan scan;
  const geometry::BeamFan fan(config_.lidar);
  const Plan plan = testing::DrivePlan({{{0.4, 0.0}, 1.0}, {{0.4, 0.8}, 4.0}, {{0.4, 0.0}, 1.0}});
  h.Minimal(plan, &scan);
  ASSERT_FALSE(scan.minimal.empty());
  testing::CSpaceGrid with_set = GridAround(plan, 1.5), points_only = GridAround(plan, 1.5);
  for (const auto& w : scan.minimal.walls) with_set.AddSegment(w);
  for (const auto& o : scan.minimal.points) with_set.AddCircle(o);
  for (int i = 0; i < fan.beams(); ++i) {
    if (scan.max_range[i] >= config_.lidar.range_max) continue;
    const geometry::Ray ray = fan.BeamRay(i);
    with_set.AddPoint(ray.origin + ray.direction * scan.max_range[i]);
    points_only.AddPoint(ray.origin + ray.direction * scan.max_range[i]);
  }
  with_set.Inflate(half_width_ - 0.01);
  points_only.Inflate(half_width_ - 0.01);
  const Vec2 start = plan.poses.front().Position(), goal = plan.poses.back().Position();
  const double slack = Slack(plan, 0.01);
  EXPECT_GE(with_set.ShortestPath(start, goal), plan.Length() - slack);
  EXPECT_LT(points_only.ShortestPath(start, goal), plan.Length() - slack - 0.1);
}

}  // namespace
}  // namespace mirage::hallucination
