#include "core/geometry/ray_cast.h"

#include <cmath>

#include "core/common/rng.h"
#include "core/geometry/shapes.h"
#include "gtest/gtest.h"

namespace mirage::geometry {
namespace {

constexpr double kStep = 1e-4;       // brute-force marching step, metres
constexpr double kTol = 2e-4;        // allowed disagreement with the marcher
constexpr double kMaxT = 12.0;       // marching length; every shape lies within this
constexpr double kAmbiguous = 1e-3;  // rays this close to grazing are not compared

Vec2 Dir(double angle) { return {std::cos(angle), std::sin(angle)}; }
Vec2 At(const Ray& r, double t) { return r.origin + r.direction * t; }

// Distance from 'p' to the infinite line through the ray.
double LineDistance(const Ray& r, Vec2 p) { return std::abs(r.direction.Cross(p - r.origin)); }

// First marching parameter t in [t0, t1] at which 'inside' holds, or kNoHit.
template <typename Inside>
double MarchFirst(const Ray& r, double t0, double t1, Inside inside) {
  const auto n = static_cast<long>(std::ceil((t1 - t0) / kStep));
  for (long k = 0; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) * kStep;
    if (inside(At(r, t))) return t;
  }
  return kNoHit;
}

// First t where the ray crosses the (thin) segment: the side of the segment's line changes
// between two steps while the crossing projects inside the segment.
double MarchSegment(const Ray& r, const Segment& s) {
  const Vec2 e = s.b - s.a;
  double prev = e.Cross(r.origin - s.a);
  const auto n = static_cast<long>(kMaxT / kStep);
  for (long k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) * kStep;
    const Vec2 p = At(r, t);
    const double side = e.Cross(p - s.a);
    if ((side <= 0.0) != (prev <= 0.0) || side == 0.0) {
      const double u = (p - s.a).Dot(e) / e.SquaredNorm();
      if (u >= 0.0 && u <= 1.0) return t - kStep * std::abs(side) / std::abs(side - prev);
    }
    prev = side;
  }
  return kNoHit;
}

Ray RandomRayTowards(common::Rng& rng, Vec2 target) {
  Ray r;
  r.origin = {rng.Uniform(-5.0, 5.0), rng.Uniform(-5.0, 5.0)};
  const Vec2 d = target - r.origin;
  // Half aimed near the target, half in any direction.
  const double angle =
      rng.Bernoulli(0.5) ? std::atan2(d.y, d.x) + rng.Uniform(-0.6, 0.6) : rng.Uniform(-M_PI, M_PI);
  r.direction = Dir(angle);
  return r;
}

OrientedBox RandomBox(common::Rng& rng) {
  OrientedBox b;
  b.centre = {rng.Uniform(-4.0, 4.0), rng.Uniform(-4.0, 4.0)};
  const double yaw = rng.Uniform(-M_PI, M_PI);
  b.cos_yaw = std::cos(yaw);
  b.sin_yaw = std::sin(yaw);
  b.half_length = rng.Uniform(0.05, 1.5);
  b.half_width = rng.Uniform(0.05, 1.5);
  return b;
}

TEST(RayCastCircleTest, MatchesBruteForceMarching) {
  common::Rng rng(1);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Circle c{{rng.Uniform(-4.0, 4.0), rng.Uniform(-4.0, 4.0)}, rng.Uniform(0.1, 2.0)};
    const Ray r = RandomRayTowards(rng, c.centre);
    if (std::abs(LineDistance(r, c.centre) - c.radius) < kAmbiguous) continue;
    const double t = RayCast(r, c);
    const double expected = MarchFirst(
        r, 0.0, kMaxT, [&](Vec2 p) { return (p - c.centre).SquaredNorm() <= c.radius * c.radius; });
    if (expected == kNoHit) {
      EXPECT_EQ(t, kNoHit) << "trial " << trial;
      ++misses;
    } else {
      ASSERT_NE(t, kNoHit) << "trial " << trial;
      EXPECT_NEAR(t, expected, kTol) << "trial " << trial;
      if (t > 0.0) {
        EXPECT_NEAR((At(r, t) - c.centre).Norm(), c.radius, 1e-9);
      }
      ++hits;
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 50);
}

TEST(RayCastCircleTest, SpecialCases) {
  const Circle c{{2.0, 0.0}, 1.0};
  EXPECT_NEAR(RayCast({{0.0, 0.0}, {1.0, 0.0}}, c), 1.0, 1e-12);
  // Origin inside (and on the boundary): 0 in any direction.
  for (double a = -3.0; a <= 3.0; a += 0.5) {
    EXPECT_EQ(RayCast({{2.3, 0.2}, Dir(a)}, c), 0.0);
    EXPECT_EQ(RayCast({{1.0, 0.0}, Dir(a)}, c), 0.0);
  }
  // Pointing away, and passing beside.
  EXPECT_EQ(RayCast({{0.0, 0.0}, {-1.0, 0.0}}, c), kNoHit);
  EXPECT_EQ(RayCast({{0.0, 0.0}, {0.0, 1.0}}, c), kNoHit);
  EXPECT_EQ(RayCast({{0.0, 1.5}, {1.0, 0.0}}, c), kNoHit);
  // Tangent ray touches at the tangent point.
  EXPECT_NEAR(RayCast({{0.0, 1.0}, {1.0, 0.0}}, c), 2.0, 1e-6);
  // Circle behind a ray whose line crosses it.
  EXPECT_EQ(RayCast({{4.0, 0.0}, {1.0, 0.0}}, c), kNoHit);
}

TEST(RayCastSegmentTest, MatchesBruteForceMarching) {
  common::Rng rng(2);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec2 mid{rng.Uniform(-4.0, 4.0), rng.Uniform(-4.0, 4.0)};
    const Vec2 half = Dir(rng.Uniform(-M_PI, M_PI)) * rng.Uniform(0.05, 2.0);
    const Segment s{mid - half, mid + half};
    const Ray r = RandomRayTowards(rng, mid);
    // Skip rays grazing an endpoint or nearly parallel to the segment.
    if (LineDistance(r, s.a) < kAmbiguous || LineDistance(r, s.b) < kAmbiguous) continue;
    if (std::abs(r.direction.Cross((s.b - s.a) * (1.0 / s.Length()))) < 0.02) continue;
    if (PointSegmentDistance(r.origin, s) < kAmbiguous) continue;
    const double t = RayCast(r, s);
    const double expected = MarchSegment(r, s);
    if (expected == kNoHit) {
      EXPECT_EQ(t, kNoHit) << "trial " << trial;
      ++misses;
    } else {
      ASSERT_NE(t, kNoHit) << "trial " << trial;
      EXPECT_NEAR(t, expected, kTol) << "trial " << trial;
      EXPECT_LT(PointSegmentDistance(At(r, t), s), 1e-9);
      ++hits;
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 50);
}

TEST(RayCastSegmentTest, CrossingAndEndpoints) {
  const Segment wall{{3.0, -1.0}, {3.0, 1.0}};
  EXPECT_NEAR(RayCast({{0.0, 0.0}, {1.0, 0.0}}, wall), 3.0, 1e-12);
  // Through an endpoint exactly.
  const double diag = std::sqrt(0.5);
  EXPECT_NEAR(RayCast({{2.0, 0.0}, {diag, diag}}, wall), std::sqrt(2.0), 1e-9);
  // Just beyond an endpoint.
  EXPECT_EQ(RayCast({{0.0, 1.01}, {1.0, 0.0}}, wall), kNoHit);
  // Pointing away.
  EXPECT_EQ(RayCast({{0.0, 0.0}, {-1.0, 0.0}}, wall), kNoHit);
  // From behind the wall, still a hit (walls are two-sided).
  EXPECT_NEAR(RayCast({{5.0, 0.5}, {-1.0, 0.0}}, wall), 2.0, 1e-12);
}

TEST(RayCastSegmentTest, ParallelAndCollinear) {
  const Ray ray{{0.0, 0.0}, {1.0, 0.0}};
  // Parallel, offset: never a hit.
  EXPECT_EQ(RayCast(ray, Segment{{1.0, 0.5}, {4.0, 0.5}}), kNoHit);
  EXPECT_EQ(RayCast(ray, Segment{{1.0, -1e-6}, {4.0, -1e-6}}), kNoHit);
  // Collinear ahead: the nearest point, in either orientation.
  EXPECT_NEAR(RayCast(ray, Segment{{2.0, 0.0}, {5.0, 0.0}}), 2.0, 1e-12);
  EXPECT_NEAR(RayCast(ray, Segment{{5.0, 0.0}, {2.0, 0.0}}), 2.0, 1e-12);
  // Collinear behind.
  EXPECT_EQ(RayCast(ray, Segment{{-5.0, 0.0}, {-2.0, 0.0}}), kNoHit);
  // Collinear through the origin: 0.
  EXPECT_EQ(RayCast(ray, Segment{{-1.0, 0.0}, {1.0, 0.0}}), 0.0);
  EXPECT_EQ(RayCast(ray, Segment{{0.0, 0.0}, {1.0, 0.0}}), 0.0);
  // Collinear along a diagonal ray.
  const double d = std::sqrt(0.5);
  const Ray diag{{1.0, 1.0}, {d, d}};
  EXPECT_NEAR(RayCast(diag, Segment{{3.0, 3.0}, {4.0, 4.0}}), 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(RayCast(diag, Segment{{0.0, 0.0}, {-1.0, -1.0}}), kNoHit);
  // A degenerate (point) segment on the ray.
  EXPECT_NEAR(RayCast(ray, Segment{{2.5, 0.0}, {2.5, 0.0}}), 2.5, 1e-12);
  EXPECT_EQ(RayCast(ray, Segment{{2.5, 0.1}, {2.5, 0.1}}), kNoHit);
}

TEST(RayCastBoxTest, MatchesBruteForceMarching) {
  common::Rng rng(3);
  int hits = 0, misses = 0, inside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const OrientedBox box = RandomBox(rng);
    const Ray r = RandomRayTowards(rng, box.centre);
    bool ambiguous = false;
    for (int k = 0; k < 4; ++k) ambiguous |= LineDistance(r, box.Corner(k)) < kAmbiguous;
    const bool near_boundary = !box.Contains(r.origin) && box.Distance(r.origin) < kAmbiguous;
    if (ambiguous || near_boundary) continue;
    const double t = RayCast(r, box);
    const double expected = MarchFirst(r, 0.0, kMaxT, [&](Vec2 p) { return box.Contains(p); });
    if (expected == kNoHit) {
      EXPECT_EQ(t, kNoHit) << "trial " << trial;
      ++misses;
    } else {
      ASSERT_NE(t, kNoHit) << "trial " << trial;
      EXPECT_NEAR(t, expected, kTol) << "trial " << trial;
      EXPECT_LT(box.Distance(At(r, t)), 1e-9);
      ++(t == 0.0 ? inside : hits);
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 50);
  EXPECT_GT(inside, 0);
}

TEST(RayCastBoxTest, SpecialCases) {
  OrientedBox box;
  box.centre = {3.0, 0.0};
  box.half_length = 1.0;
  box.half_width = 0.5;
  EXPECT_NEAR(RayCast({{0.0, 0.0}, {1.0, 0.0}}, box), 2.0, 1e-12);
  EXPECT_EQ(RayCast({{0.0, 0.0}, {-1.0, 0.0}}, box), kNoHit);
  EXPECT_EQ(RayCast({{0.0, 0.6}, {1.0, 0.0}}, box), kNoHit);
  // Along an edge (closed box): a hit.
  EXPECT_NEAR(RayCast({{0.0, 0.5}, {1.0, 0.0}}, box), 2.0, 1e-12);
  // Origin inside: 0 in every direction.
  for (double a = -3.0; a <= 3.0; a += 0.25) {
    EXPECT_EQ(RayCast({{3.5, -0.2}, Dir(a)}, box), 0.0);
  }
  // Beyond the box, pointing further away.
  EXPECT_EQ(RayCast({{5.0, 0.0}, {1.0, 0.0}}, box), kNoHit);
  // Rotated 90 degrees: now 1.0 long in y.
  box.cos_yaw = 0.0;
  box.sin_yaw = 1.0;
  EXPECT_NEAR(RayCast({{0.0, 0.0}, {1.0, 0.0}}, box), 2.5, 1e-12);
  EXPECT_NEAR(RayCast({{3.0, -5.0}, {0.0, 1.0}}, box), 4.0, 1e-12);
}

TEST(LineBoxIntervalTest, MatchesBruteForceMarching) {
  common::Rng rng(4);
  int crossings = 0, inside = 0, misses = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const OrientedBox box = RandomBox(rng);
    const Ray r = RandomRayTowards(rng, box.centre);
    bool ambiguous = false;
    for (int k = 0; k < 4; ++k) ambiguous |= LineDistance(r, box.Corner(k)) < kAmbiguous;
    if (ambiguous) continue;
    // The infinite line: march from -kMaxT to kMaxT, find the first and last inside.
    const double first = MarchFirst(r, -kMaxT, kMaxT, [&](Vec2 p) { return box.Contains(p); });
    const Ray reversed{r.origin, r.direction * -1.0};
    const double last_rev =
        MarchFirst(reversed, -kMaxT, kMaxT, [&](Vec2 p) { return box.Contains(p); });
    double t_in = 0.0, t_out = 0.0;
    const bool hit = LineBoxInterval(r, box, &t_in, &t_out);
    if (first == kNoHit) {
      EXPECT_FALSE(hit) << "trial " << trial;
      ++misses;
      continue;
    }
    ASSERT_TRUE(hit) << "trial " << trial;
    EXPECT_NEAR(t_in, first, kTol) << "trial " << trial;
    EXPECT_NEAR(t_out, -last_rev, kTol) << "trial " << trial;
    EXPECT_LE(t_in, t_out);
    if (box.Contains(r.origin)) {
      EXPECT_LT(t_in, 0.0);
      EXPECT_GT(t_out, 0.0);
      ++inside;
    } else {
      ++crossings;
    }
  }
  EXPECT_GT(crossings, 100);
  EXPECT_GT(inside, 0);
  EXPECT_GT(misses, 30);
}

TEST(LineBoxIntervalTest, KnownIntervals) {
  OrientedBox box;
  box.centre = {0.0, 0.0};
  box.half_length = 2.0;
  box.half_width = 1.0;
  double t_in = 0.0, t_out = 0.0;
  // Origin inside: t_in negative.
  ASSERT_TRUE(LineBoxInterval({{0.5, 0.0}, {1.0, 0.0}}, box, &t_in, &t_out));
  EXPECT_NEAR(t_in, -2.5, 1e-12);
  EXPECT_NEAR(t_out, 1.5, 1e-12);
  // Box entirely behind: both negative, and RayCast reports no hit.
  ASSERT_TRUE(LineBoxInterval({{5.0, 0.0}, {1.0, 0.0}}, box, &t_in, &t_out));
  EXPECT_NEAR(t_in, -7.0, 1e-12);
  EXPECT_NEAR(t_out, -3.0, 1e-12);
  EXPECT_EQ(RayCast({{5.0, 0.0}, {1.0, 0.0}}, box), kNoHit);
  // Axis-parallel line outside the slab.
  EXPECT_FALSE(LineBoxInterval({{0.0, 1.5}, {1.0, 0.0}}, box, &t_in, &t_out));
  EXPECT_FALSE(LineBoxInterval({{3.0, 0.0}, {0.0, 1.0}}, box, &t_in, &t_out));
  // Axis-parallel line inside the slab, vertical.
  ASSERT_TRUE(LineBoxInterval({{1.0, -4.0}, {0.0, 1.0}}, box, &t_in, &t_out));
  EXPECT_NEAR(t_in, 3.0, 1e-12);
  EXPECT_NEAR(t_out, 5.0, 1e-12);
}

}  // namespace
}  // namespace mirage::geometry
