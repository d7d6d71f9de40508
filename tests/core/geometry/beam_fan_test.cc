#include "core/geometry/beam_fan.h"

#include <cmath>
#include <functional>
#include <set>
#include <utility>
#include <vector>

#include "core/common/rng.h"
#include "core/geometry/lidar_spec.h"
#include "core/geometry/ray_cast.h"
#include "core/geometry/shapes.h"
#include "gtest/gtest.h"

namespace mirage::geometry {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Layouts to test: the UST-10LX, the same mounted off-centre and rotated, a full circle mounted
// backwards, and a small sparse fan.
std::vector<LidarSpec> Specs() {
  std::vector<LidarSpec> specs;
  specs.push_back(LidarSpec::Ust10lx());
  LidarSpec offset = LidarSpec::Ust10lx(4.0);
  offset.mount = {0.12, -0.05, 0.4};
  specs.push_back(offset);
  LidarSpec full;
  full.beams = 360;
  full.angle_min = -M_PI;
  full.angle_increment = kTwoPi / 360.0;
  full.mount = {-0.1, 0.08, M_PI};
  specs.push_back(full);
  LidarSpec sparse;
  sparse.beams = 9;
  sparse.angle_min = -1.0;
  sparse.angle_increment = 0.25;
  sparse.mount = {0.0, 0.0, -2.5};
  specs.push_back(sparse);
  return specs;
}

double BeamAngle(const LidarSpec& spec, int i) { return spec.mount.yaw + spec.BeamAngle(i); }

// Offset of 'angle' past 'lo', wrapped into [0, 2 pi).
double WrappedOffset(double angle, double lo) {
  double m = std::fmod(angle - lo, kTwoPi);
  if (m < 0.0) m += kTwoPi;
  return m;
}

bool AngleInSector(double angle, double lo, double hi) {
  return WrappedOffset(angle, lo) <= hi - lo;
}

// The beams ForBeamsInSector reports, checking that the runs are disjoint and at most two.
std::set<int> SectorBeams(const BeamFan& fan, double lo, double hi) {
  std::set<int> beams;
  int runs = 0;
  fan.ForBeamsInSector(lo, hi, [&](int first, int last) {
    ++runs;
    EXPECT_LE(0, first);
    EXPECT_LE(first, last);
    EXPECT_LT(last, fan.beams());
    for (int i = first; i <= last; ++i) EXPECT_TRUE(beams.insert(i).second) << "beam " << i;
  });
  EXPECT_LE(runs, 2);
  return beams;
}

TEST(BeamFanTest, DirectionsAreUnitAndFollowTheSpecWithMountYaw) {
  for (const LidarSpec& spec : Specs()) {
    const BeamFan fan(spec);
    ASSERT_EQ(fan.beams(), spec.beams);
    EXPECT_DOUBLE_EQ(fan.origin().x, spec.mount.x);
    EXPECT_DOUBLE_EQ(fan.origin().y, spec.mount.y);
    for (int i = 0; i < spec.beams; ++i) {
      const Ray r = fan.BeamRay(i);
      EXPECT_NEAR(r.direction.Norm(), 1.0, 1e-12);
      const double a = BeamAngle(spec, i);
      EXPECT_NEAR(r.direction.x, std::cos(a), 1e-12) << "beam " << i;
      EXPECT_NEAR(r.direction.y, std::sin(a), 1e-12) << "beam " << i;
      EXPECT_EQ(fan.cos()[i], r.direction.x);
      EXPECT_EQ(fan.sin()[i], r.direction.y);
      EXPECT_EQ(r.origin.x, spec.mount.x);
      EXPECT_EQ(r.origin.y, spec.mount.y);
    }
  }
}

TEST(BeamFanTest, UstCentreBeamsPointForward) {
  const BeamFan fan(LidarSpec::Ust10lx());
  // Beams 359 and 360 straddle +x symmetrically.
  EXPECT_NEAR(fan.BeamRay(359).direction.y, -fan.BeamRay(360).direction.y, 1e-12);
  EXPECT_GT(fan.BeamRay(359).direction.x, 0.9999);
  EXPECT_NEAR(std::atan2(fan.BeamRay(0).direction.y, fan.BeamRay(0).direction.x), -2.35619449,
              1e-9);
}

TEST(BeamFanTest, ForBeamsInSectorMatchesBruteForce) {
  common::Rng rng(1);
  for (const LidarSpec& spec : Specs()) {
    const BeamFan fan(spec);
    int checked = 0, nonempty = 0, empty = 0, two_runs = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      // Sectors as the *Sector functions make them: a centre in (-pi, pi] and up to pi either
      // side (so lo and hi lie in (-2 pi, 2 pi) and may cross +-pi); some very narrow.
      const double centre = rng.Uniform(-M_PI, M_PI);
      const double spread = rng.Bernoulli(0.2) ? 0.01 : M_PI;
      const double lo = centre - rng.Uniform(0.0, spread);
      const double hi = centre + rng.Uniform(0.0, spread);
      const double width = hi - lo;
      // Skip sectors with a beam within 1e-7 of a boundary (the function has a 1e-9 slack).
      bool ambiguous = false;
      std::set<int> expected;
      for (int i = 0; i < spec.beams; ++i) {
        const double a = BeamAngle(spec, i);
        const double off = WrappedOffset(a, lo);
        if (std::abs(off - width) < 1e-7 || off < 1e-7 || off > kTwoPi - 1e-7) ambiguous = true;
        if (AngleInSector(a, lo, hi)) expected.insert(i);
      }
      if (ambiguous) continue;
      ++checked;
      const std::set<int> got = SectorBeams(fan, lo, hi);
      ASSERT_EQ(got, expected) << "lo " << lo << " hi " << hi;
      ++(expected.empty() ? empty : nonempty);
      int runs = 0;
      fan.ForBeamsInSector(lo, hi, [&](int, int) { ++runs; });
      two_runs += runs == 2 ? 1 : 0;
    }
    EXPECT_GT(checked, 2000);
    EXPECT_GT(nonempty, 500);
    EXPECT_GT(two_runs, 10);
    if (spec.beams < 360) {
      EXPECT_GT(empty, 50);  // sectors outside the fan
    }
  }
}

TEST(BeamFanTest, ForBeamsInSectorAcceptsSectorsAnyTurnsAway) {
  // The same sector shifted by whole turns selects the same beams.
  const BeamFan fan(Specs().front());
  common::Rng rng(2);
  for (int trial = 0; trial < 500; ++trial) {
    const double lo = rng.Uniform(-M_PI, M_PI) + 1e-4 * rng.Uniform();
    const double hi = lo + rng.Uniform(0.0, 1.9 * M_PI);
    const std::set<int> base = SectorBeams(fan, lo, hi);
    for (int turns : {-3, -2, -1, 1, 2, 5}) {
      const double shift = 2.0 * M_PI * turns;
      ASSERT_EQ(SectorBeams(fan, lo + shift, hi + shift), base)
          << "lo " << lo << " turns " << turns;
    }
  }
  // The case that dropped beams before the shift: [6.06, 10.58] on the UST-10LX.
  const BeamFan ust(LidarSpec::Ust10lx());
  EXPECT_EQ(SectorBeams(ust, 6.06, 10.58), SectorBeams(ust, 6.06 - 2 * M_PI, 10.58 - 2 * M_PI));
}

TEST(BeamFanTest, ForBeamsInSectorEdgeCases) {
  const LidarSpec spec = LidarSpec::Ust10lx();
  const BeamFan fan(spec);
  // Whole fan.
  EXPECT_EQ(SectorBeams(fan, -M_PI, M_PI).size(), 720u);
  // Exactly one beam's angle as a zero-width sector.
  EXPECT_EQ(SectorBeams(fan, spec.BeamAngle(100), spec.BeamAngle(100)), std::set<int>{100});
  // The same sector one turn up and one turn down.
  EXPECT_EQ(SectorBeams(fan, spec.BeamAngle(7) + kTwoPi, spec.BeamAngle(9) + kTwoPi),
            (std::set<int>{7, 8, 9}));
  EXPECT_EQ(SectorBeams(fan, spec.BeamAngle(700) - kTwoPi, spec.BeamAngle(701) - kTwoPi),
            (std::set<int>{700, 701}));
  // Behind the robot (the UST's blind 90 degrees).
  EXPECT_TRUE(SectorBeams(fan, 2.4, 3.8).empty());
  // Crossing +-pi: from beam 715 round the back to beam 3.
  const std::set<int> wrap = SectorBeams(fan, spec.BeamAngle(715), spec.BeamAngle(3) + kTwoPi);
  EXPECT_EQ(wrap, (std::set<int>{0, 1, 2, 3, 715, 716, 717, 718, 719}));
}

// Checks the sector of one shape against every beam: a beam that hits lies in the sector
// (and, with a margin, a beam well inside the sector hits).
template <typename Shape>
void CheckSector(const BeamFan& fan, const Shape& shape, double lo, double hi, int* hits,
                 int* tight_checks) {
  ASSERT_LT(hi - lo, kTwoPi);
  const std::set<int> in_sector = SectorBeams(fan, lo, hi);
  for (int i = 0; i < fan.beams(); ++i) {
    const bool hit = RayCast(fan.BeamRay(i), shape) != kNoHit;
    if (hit) {
      ++*hits;
      EXPECT_EQ(in_sector.count(i), 1u)
          << "beam " << i << " hits but is outside [" << lo << ", " << hi << "]";
    }
    // Tightness: well inside the sector means a hit.
    const double a = BeamAngle(fan.spec(), i);
    if (AngleInSector(a, lo + 1e-4, hi - 1e-4) && hi - lo > 2e-4) {
      ++*tight_checks;
      EXPECT_TRUE(hit) << "beam " << i << " well inside [" << lo << ", " << hi << "] misses";
    }
  }
}

Vec2 RandomPoint(common::Rng& rng) { return {rng.Uniform(-3.0, 3.0), rng.Uniform(-3.0, 3.0)}; }

TEST(BeamFanTest, BoxSectorNeverDropsAHit) {
  common::Rng rng(2);
  for (const LidarSpec& spec : Specs()) {
    const BeamFan fan(spec);
    int outside = 0, hits = 0, tight = 0;
    for (int trial = 0; trial < 300; ++trial) {
      OrientedBox box;
      box.centre = RandomPoint(rng);
      const double yaw = rng.Uniform(-M_PI, M_PI);
      box.cos_yaw = std::cos(yaw);
      box.sin_yaw = std::sin(yaw);
      box.half_length = rng.Uniform(0.02, 1.5);
      box.half_width = rng.Uniform(0.02, 1.5);
      double lo = 0.0, hi = 0.0;
      const bool ok = fan.BoxSector(box, &lo, &hi);
      EXPECT_EQ(ok, !box.Contains(fan.origin())) << "trial " << trial;
      if (!ok) continue;
      ++outside;
      CheckSector(fan, box, lo, hi, &hits, &tight);
    }
    EXPECT_GT(outside, 200);
    EXPECT_GT(hits, 20 * spec.beams);
    EXPECT_GT(tight, 20 * spec.beams);
  }
}

TEST(BeamFanTest, SegmentSectorNeverDropsAHit) {
  common::Rng rng(3);
  for (const LidarSpec& spec : Specs()) {
    const BeamFan fan(spec);
    int hits = 0, tight = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Vec2 a = RandomPoint(rng);
      // Some segments start at a sensor-adjacent point, some pass close by.
      const Vec2 b =
          rng.Bernoulli(0.2) ? fan.origin() * 2.0 - a + Vec2{1e-3, 0.0} : RandomPoint(rng);
      const Segment s{a, b};
      double lo = 0.0, hi = 0.0;
      ASSERT_TRUE(fan.SegmentSector(s, &lo, &hi)) << "trial " << trial;
      CheckSector(fan, s, lo, hi, &hits, &tight);
    }
    EXPECT_GT(hits, 20 * spec.beams);
    EXPECT_GT(tight, 20 * spec.beams);
  }
}

TEST(BeamFanTest, CircleSectorNeverDropsAHit) {
  common::Rng rng(4);
  for (const LidarSpec& spec : Specs()) {
    const BeamFan fan(spec);
    int outside = 0, hits = 0, tight = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Circle c{RandomPoint(rng), rng.Uniform(0.01, 1.5)};
      double lo = 0.0, hi = 0.0;
      const bool ok = fan.CircleSector(c, &lo, &hi);
      EXPECT_EQ(ok, (c.centre - fan.origin()).Norm() > c.radius) << "trial " << trial;
      if (!ok) continue;
      ++outside;
      CheckSector(fan, c, lo, hi, &hits, &tight);
    }
    EXPECT_GT(outside, 200);
    EXPECT_GT(hits, 20 * spec.beams);
    EXPECT_GT(tight, 20 * spec.beams);
  }
}

TEST(BeamFanTest, SectorsAreFalseWhenTheOriginIsInside) {
  LidarSpec spec = LidarSpec::Ust10lx();
  spec.mount = {0.2, 0.1, 0.3};
  const BeamFan fan(spec);
  const Vec2 o = fan.origin();
  double lo = 0.0, hi = 0.0;
  OrientedBox box;
  box.centre = o + Vec2{0.3, -0.1};
  box.half_length = 0.5;
  box.half_width = 0.2;
  EXPECT_FALSE(fan.BoxSector(box, &lo, &hi));
  box.centre = o + Vec2{0.5, 0.0};  // origin on the boundary
  EXPECT_FALSE(fan.BoxSector(box, &lo, &hi));
  EXPECT_FALSE(fan.CircleSector({o + Vec2{0.1, 0.1}, 0.5}, &lo, &hi));
  EXPECT_FALSE(fan.CircleSector({o + Vec2{0.5, 0.0}, 0.5}, &lo, &hi));  // on the boundary
  EXPECT_FALSE(fan.SegmentSector({o - Vec2{1.0, 1.0}, o + Vec2{2.0, 2.0}}, &lo, &hi));
  EXPECT_FALSE(fan.SegmentSector({o, o + Vec2{0.0, 1.0}}, &lo, &hi));
  // Just outside: a sector, nearly pi wide for the box and the segment.
  box.centre = o + Vec2{0.5 + 1e-6, 0.0};
  ASSERT_TRUE(fan.BoxSector(box, &lo, &hi));
  EXPECT_NEAR(hi - lo, M_PI, 1e-3);
  ASSERT_TRUE(fan.SegmentSector({o + Vec2{1e-6, -1.0}, o + Vec2{1e-6, 1.0}}, &lo, &hi));
  EXPECT_NEAR(hi - lo, M_PI, 1e-3);
  EXPECT_NEAR(0.5 * (lo + hi), 0.0, 1e-3);
}

TEST(BeamFanTest, KnownSectors) {
  LidarSpec spec = LidarSpec::Ust10lx();
  spec.mount = {1.0, 1.0, 0.0};
  const BeamFan fan(spec);
  double lo = 0.0, hi = 0.0;
  // A circle of radius 1 at distance 2 straight along +y from the sensor: 60 degrees wide.
  ASSERT_TRUE(fan.CircleSector({{1.0, 3.0}, 1.0}, &lo, &hi));
  EXPECT_NEAR(lo, M_PI / 2 - M_PI / 6, 1e-5);
  EXPECT_NEAR(hi, M_PI / 2 + M_PI / 6, 1e-5);
  // A segment behind the sensor from angle 3pi/4 to -3pi/4 (crossing pi).
  ASSERT_TRUE(fan.SegmentSector({{0.0, 2.0}, {0.0, 0.0}}, &lo, &hi));
  EXPECT_NEAR(hi - lo, M_PI / 2, 1e-5);
  EXPECT_NEAR(NormalizeAngle(0.5 * (lo + hi)), M_PI, 1e-5);
  // An axis-aligned box ahead.
  OrientedBox box;
  box.centre = {3.0, 1.0};
  box.half_length = 1.0;
  box.half_width = 1.0;
  ASSERT_TRUE(fan.BoxSector(box, &lo, &hi));
  EXPECT_NEAR(lo, -M_PI / 4, 1e-5);
  EXPECT_NEAR(hi, M_PI / 4, 1e-5);
}

}  // namespace
}  // namespace mirage::geometry
