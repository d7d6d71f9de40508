#include "core/hallucination/swept_footprint.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "core/common/rng.h"
#include "tests/support/swept_hulls.h"
#include "tests/support/test_plans.h"

namespace mirage::hallucination {
namespace {

using geometry::Vec2;

using Region = std::function<bool(Vec2)>;

// The first t >= from (step 'step') at which the beam is outside 'region', by marching.
double MarchOut(const Region& region, const geometry::Ray& ray, double from, double range_max,
                double step) {
  for (double t = from; t <= range_max; t += step) {
    if (!region(ray.origin + ray.direction * t)) return t;
  }
  return range_max;
}

// The first t >= from at which the beam is inside 'region'.
double MarchIn(const Region& region, const geometry::Ray& ray, double from, double range_max,
               double step) {
  for (double t = from; t <= range_max; t += step) {
    if (region(ray.origin + ray.direction * t)) return t;
  }
  return range_max;
}

TEST(SweptFootprintTest, StraightPlanIsACorridorOfTheFootprintsWidth) {
  const geometry::Footprint footprint;  // 0.508 x 0.430
  const geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  const Plan plan = testing::DrivePlan({{{0.5, 0.0}, 3.0}});  // 1.5 m straight
  SweptFootprint swept(footprint, plan);
  SweptFootprintCaster caster(lidar);
  BeamExits exits;
  caster.Cast(swept, &exits);
  const double w = footprint.HalfWidth(), hl = footprint.HalfLength();
  const double front = plan.Length() + hl;
  for (int i = 0; i < lidar.beams; ++i) {
    const double a = lidar.BeamAngle(i);
    const double c = std::cos(a), s = std::abs(std::sin(a));
    double expected = s > 1e-12 ? w / s : INFINITY;              // the corridor's side walls
    expected = std::min(expected, c > 0 ? front / c : hl / -c);  // front end or back
    expected = std::min(expected, lidar.range_max);
    EXPECT_NEAR(exits.exit[i], expected, 1e-5) << "beam " << i << " angle " << a;
    EXPECT_FLOAT_EQ(exits.reentry[i], static_cast<float>(lidar.range_max));
  }
  // The beam nearest straight ahead reaches the corridor's front end; the one nearest the
  // left side reads the half width.
  EXPECT_NEAR(exits.exit[lidar.beams / 2], front, 1e-4);
  const int left =
      static_cast<int>(std::lround((M_PI / 2 - lidar.angle_min) / lidar.angle_increment));
  EXPECT_NEAR(exits.exit[left], w, 1e-4);
}

TEST(SweptFootprintTest, ExitsAndReentriesMatchBruteForceOnRandomPlans) {
  common::Rng rng(7);
  const geometry::Footprint footprint;
  geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  lidar.beams = 180;
  lidar.angle_increment = 2.0 * 2.35619449 / 179.0;
  SweptFootprintCaster caster(lidar);
  BeamExits exits;
  int reentries = 0;
  constexpr double kStep = 2e-4, kTol = 5e-4;  // metres: march step, normal-distance slack
  for (int trial = 0; trial < 6; ++trial) {
    // Tight curves (radius down to 0.2 m) so beams cross the swept region more than once.
    const Plan plan = testing::DrivePlan(testing::RandomArcs(rng, 3.0, 0.2, 4.0));
    const SweptFootprint swept(footprint, plan);
    const testing::SweptHulls hulls(swept);
    // The caster's region lies between the plain union of the placed boxes and the union of the
    // hulls of successive placements; compare with both, each given a little normal slack.
    const Region inner = [&](Vec2 p) { return swept.Contains(p, -kTol); };
    const Region outer = [&](Vec2 p) { return hulls.Contains(p, kTol); };
    caster.Cast(swept, &exits);
    for (int i = 0; i < lidar.beams; ++i) {
      const geometry::Ray ray = caster.fan().BeamRay(i);
      const double range = lidar.range_max;
      const double early = MarchOut(inner, ray, 0.0, range, kStep);
      const double late = MarchOut(outer, ray, 0.0, range, kStep);
      ASSERT_GE(exits.exit[i], early - kStep) << "trial " << trial << " beam " << i;
      ASSERT_LE(exits.exit[i], late + kStep) << "trial " << trial << " beam " << i;
      if (exits.exit[i] >= range) continue;
      // Between exit and re-entry the beam is outside; the re-entry is where it comes back.
      const double first_back = MarchIn(outer, ray, late + kStep, range, kStep);
      const double surely_back = MarchIn(inner, ray, exits.exit[i] + kStep, range, kStep);
      // (A re-entry before 'late' closes a gap that the hulls fill anyway: within the bounds.)
      if (exits.reentry[i] > late + kStep) {
        ASSERT_GE(exits.reentry[i], first_back - kStep) << "trial " << trial << " beam " << i;
      }
      ASSERT_LE(exits.reentry[i], surely_back + kStep) << "trial " << trial << " beam " << i;
      if (exits.reentry[i] < range) ++reentries;
    }
  }
  EXPECT_GT(reentries, 5) << "the random plans should exercise re-entry";
}

TEST(SweptFootprintTest, NoSpuriousReentriesAlongSmoothTurns) {
  // Gentle and moderate turns never bring a beam back into the corridor right after it left:
  // notches between discrete placements are bridged.
  const geometry::Footprint footprint;
  const geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  SweptFootprintCaster caster(lidar);
  BeamExits exits;
  for (double w : {0.2, 0.45, 0.7}) {
    const Plan plan = testing::DrivePlan({{{0.5, w}, 5.0}});
    caster.Cast(SweptFootprint(footprint, plan), &exits);
    for (int i = 0; i < lidar.beams; ++i) {
      if (exits.reentry[i] < lidar.range_max) {
        EXPECT_GT(exits.reentry[i] - exits.exit[i], 0.05) << "w " << w << " beam " << i;
      }
    }
  }
}

TEST(SweptFootprintTest, MountOffsetMovesTheSensor) {
  const geometry::Footprint footprint;
  geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  lidar.mount = {0.1, 0.0, 0.0};
  const Plan plan = testing::DrivePlan({{{0.5, 0.0}, 3.0}});
  SweptFootprintCaster caster(lidar);
  BeamExits exits;
  caster.Cast(SweptFootprint(footprint, plan), &exits);
  // The last beam points 135 degrees left; from x = 0.1 it reaches the back end later.
  const double a = lidar.BeamAngle(lidar.beams - 1);
  const double expected =
      std::min(footprint.HalfWidth() / std::sin(a), (footprint.HalfLength() + 0.1) / -std::cos(a));
  EXPECT_NEAR(exits.exit[lidar.beams - 1], expected, 1e-5);
}

TEST(SweptFootprintTest, ContainsAndDistance) {
  const geometry::Footprint footprint;
  const Plan plan = testing::DrivePlan({{{0.5, 0.0}, 2.0}});
  const SweptFootprint swept(footprint, plan);
  EXPECT_TRUE(swept.Contains({0.5, 0.2}));
  EXPECT_FALSE(swept.Contains({0.5, 0.3}));
  EXPECT_TRUE(swept.Contains({0.5, 0.3}, 0.1));
  EXPECT_NEAR(swept.Distance({0.5, 0.5}), 0.5 - footprint.HalfWidth(), 1e-9);
  EXPECT_DOUBLE_EQ(swept.Distance({0.5, 0.0}), 0.0);
}

}  // namespace
}  // namespace mirage::hallucination
