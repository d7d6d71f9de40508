#include "core/hallucination/minimal_set.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/common/rng.h"
#include "core/hallucination/hallucinator.h"
#include "tests/support/test_plans.h"

namespace mirage::hallucination {
namespace {

using geometry::Vec2;

HallucinationConfig MinimalConfigForTest() {
  HallucinationConfig c;
  c.technique = data::Technique::kMinimal;
  return c;
}

// True when the segment p-q crosses (or touches) the wall.
bool Crosses(Vec2 p, Vec2 q, const geometry::Segment& wall) {
  const Vec2 d = q - p, e = wall.b - wall.a;
  const double side_p = e.Cross(p - wall.a), side_q = e.Cross(q - wall.a);
  const double side_a = d.Cross(wall.a - p), side_b = d.Cross(wall.b - p);
  return side_p * side_q <= 0.0 && side_a * side_b <= 0.0;
}

// True when 'p' is strictly inside the swept footprint (deeper than 'depth').
bool StrictlyInside(const SweptFootprint& swept, Vec2 p, double depth = 1e-6) {
  return swept.Contains(p, -depth);
}

TEST(MinimalSetTest, StraightPlanNeedsNoObstacle) {
  Hallucinator h(MinimalConfigForTest());
  HallucinatedScan scan;
  h.Minimal(testing::DrivePlan({{{0.4, 0.0}, 8.0}}), &scan);
  EXPECT_TRUE(scan.minimal.empty());
  for (size_t i = 0; i < scan.max_range.size(); ++i) {
    EXPECT_FLOAT_EQ(scan.max_range[i], 2.5f) << "beam " << i;
  }
}

TEST(MinimalSetTest, CurveGetsObstaclesOnTheInsideOnly) {
  Hallucinator h(MinimalConfigForTest());
  HallucinatedScan scan;
  // A left arc of radius 0.8 m: the inside is to the left (+y side of the path).
  const Plan plan = testing::DrivePlan({{{0.4, 0.5}, 6.0}});
  h.Minimal(plan, &scan);
  ASSERT_FALSE(scan.minimal.empty());
  const Vec2 centre{0.0, 0.8};  // the arc's centre of curvature
  const double w = h.config().footprint.HalfWidth();
  for (const geometry::Segment& wall : scan.minimal.walls) {
    for (double u = 0.0; u <= 1.0; u += 0.1) {
      const Vec2 p = wall.a + (wall.b - wall.a) * u;
      EXPECT_GT(p.y, 0.0) << "a wall right of the start of a left turn";
      EXPECT_LT((p - centre).Norm(), 0.8 + w) << "a wall beyond the outer edge";
    }
  }
  for (const geometry::Circle& c : scan.minimal.points) {
    EXPECT_LE((c.centre - centre).Norm(), 0.8 - w);
  }
}

TEST(MinimalSetTest, ObstaclesNeverTouchTheSweptFootprint) {
  common::Rng rng(3);
  Hallucinator h(MinimalConfigForTest());
  HallucinatedScan scan;
  int walls = 0, points = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Plan plan = testing::DrivePlan(testing::RandomArcs(rng, 2.75, 0.15, 4.0));
    h.Minimal(plan, &scan);
    walls += static_cast<int>(scan.minimal.walls.size());
    points += static_cast<int>(scan.minimal.points.size());
    for (const geometry::Segment& wall : scan.minimal.walls) {
      for (double u = 0.0; u <= 1.0; u += 0.02) {
        EXPECT_FALSE(StrictlyInside(scan.swept, wall.a + (wall.b - wall.a) * u))
            << "trial " << trial;
      }
    }
    for (const geometry::Circle& c : scan.minimal.points) {
      EXPECT_GE(scan.swept.Distance(c.centre), c.radius - 1e-9) << "trial " << trial;
    }
  }
  EXPECT_GT(walls, 40);
  EXPECT_GT(points, 0);
}

TEST(MinimalSetTest, SmallDeviationGivesAPointTouchingTheInnerEdge) {
  HallucinationConfig config = MinimalConfigForTest();
  Hallucinator h(config);
  HallucinatedScan scan;
  // A gentle right arc (radius 5 m): even over the whole 2.4 m the sagitta (14 cm) is under
  // the half width.
  h.Minimal(testing::DrivePlan({{{0.4, -0.08}, 6.0}}), &scan);
  EXPECT_TRUE(scan.minimal.walls.empty());
  ASSERT_FALSE(scan.minimal.points.empty());
  for (const geometry::Circle& c : scan.minimal.points) {
    EXPECT_LT(c.centre.y, 0.0);  // right turn: inside is -y
    EXPECT_NEAR(scan.swept.Distance(c.centre), c.radius, 0.01);
  }
}

TEST(MinimalSetTest, MaxRangeIsTheFirstObstacleOrReentry) {
  common::Rng rng(5);
  Hallucinator h(MinimalConfigForTest());
  HallucinatedScan scan;
  const geometry::BeamFan fan(h.config().lidar);
  int constrained = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Plan plan = testing::DrivePlan(testing::RandomArcs(rng, 2.75, 0.3, 3.5));
    h.Minimal(plan, &scan);
    for (int i = 0; i < fan.beams(); i += 5) {
      const float max = scan.max_range[i];
      ASSERT_GE(max, scan.exits.exit[i]);
      const geometry::Ray ray = fan.BeamRay(i);
      // The max range ends on something: the swept footprint, a wall, a point, or the limit.
      const Vec2 end = ray.origin + ray.direction * max;
      bool on_something = max >= 2.5f || scan.swept.Contains(end, 1e-5);
      for (const auto& wall : scan.minimal.walls) {
        on_something = on_something || geometry::PointSegmentDistance(end, wall) < 1e-5;
      }
      for (const auto& c : scan.minimal.points) {
        on_something = on_something || (end - c.centre).Norm() <= c.radius + 1e-5;
      }
      ASSERT_TRUE(on_something) << "trial " << trial << " beam " << i << " max " << max;
      // And nothing lies before it: march from the exit, stepping across walls exactly.
      Vec2 previous = ray.origin + ray.direction * scan.exits.exit[i];
      for (double t = scan.exits.exit[i] + 1e-3; t < max - 1e-3; t += 1e-3) {
        const Vec2 p = ray.origin + ray.direction * t;
        ASSERT_FALSE(scan.swept.Contains(p)) << "trial " << trial << " beam " << i << " t " << t;
        for (const auto& wall : scan.minimal.walls) {
          ASSERT_FALSE(Crosses(previous, p, wall)) << "trial " << trial << " beam " << i;
        }
        for (const auto& c : scan.minimal.points) ASSERT_GT((p - c.centre).Norm(), c.radius);
        previous = p;
      }
      if (max < 2.5f - 1e-3f) ++constrained;
    }
  }
  EXPECT_GT(constrained, 100);
}

TEST(MinimalSetTest, ValidateRejectsNonsense) {
  MinimalConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.triple_half_span_m = 0.0;
  EXPECT_FALSE(c.Validate().ok());
  c = MinimalConfig{};
  c.point_radius_m = NAN;
  EXPECT_FALSE(c.Validate().ok());
}

}  // namespace
}  // namespace mirage::hallucination
