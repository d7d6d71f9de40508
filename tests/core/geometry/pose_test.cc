#include "core/geometry/pose.h"

#include <cmath>
#include <limits>

#include "core/common/rng.h"
#include "gtest/gtest.h"

namespace mirage::geometry {
namespace {

constexpr double kTol = 1e-9;

Pose2 RandomPose(common::Rng& rng) {
  return {rng.Uniform(-20.0, 20.0), rng.Uniform(-20.0, 20.0), rng.Uniform(-M_PI, M_PI)};
}

// Angular difference wrapped to (-pi, pi], so pi and -pi count as equal.
double AngleDiff(double a, double b) { return std::abs(NormalizeAngle(a - b)); }

void ExpectPoseNear(const Pose2& a, const Pose2& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_LE(AngleDiff(a.yaw, b.yaw), tol) << a.yaw << " vs " << b.yaw;
}

TEST(NormalizeAngleTest, EdgeCases) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-M_PI), M_PI);
  EXPECT_NEAR(NormalizeAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(2.0 * M_PI), 0.0, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-2.0 * M_PI), 0.0, 1e-12);
  EXPECT_NEAR(NormalizeAngle(0.5 * M_PI + 4.0 * M_PI), 0.5 * M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-0.5 * M_PI - 6.0 * M_PI), -0.5 * M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(1.5 * M_PI), -0.5 * M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(NormalizeAngle(1.0), 1.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-1.0), -1.0);
  // Just inside the boundary.
  const double below_pi = std::nextafter(M_PI, 0.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(below_pi), below_pi);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-below_pi), -below_pi);
}

TEST(NormalizeAngleTest, RandomAnglesLandInRangeAndDifferByWholeTurns) {
  common::Rng rng(1);
  for (int i = 0; i < 10000; ++i) {
    const double a = rng.Uniform(-100.0, 100.0);
    const double n = NormalizeAngle(a);
    ASSERT_GT(n, -M_PI);
    ASSERT_LE(n, M_PI);
    const double turns = (a - n) / (2.0 * M_PI);
    ASSERT_NEAR(turns, std::round(turns), 1e-9) << a;
    // Idempotent.
    ASSERT_DOUBLE_EQ(NormalizeAngle(n), n);
  }
}

TEST(PoseTest, TransformKnownValues) {
  const Pose2 p{1.0, 2.0, M_PI / 2};
  const Vec2 q = p.Transform({1.0, 0.0});
  EXPECT_NEAR(q.x, 1.0, kTol);
  EXPECT_NEAR(q.y, 3.0, kTol);
  const Vec2 r = p.Rotate({1.0, 0.0});
  EXPECT_NEAR(r.x, 0.0, kTol);
  EXPECT_NEAR(r.y, 1.0, kTol);
  const Vec2 back = p.InverseTransform({1.0, 3.0});
  EXPECT_NEAR(back.x, 1.0, kTol);
  EXPECT_NEAR(back.y, 0.0, kTol);
}

TEST(PoseTest, ComposeKnownValue) {
  const Pose2 a{1.0, 0.0, M_PI / 2};
  const Pose2 b{2.0, 0.0, M_PI / 2};
  ExpectPoseNear(a.Compose(b), {1.0, 2.0, M_PI}, kTol);
}

TEST(PoseTest, ComposeWithInverseIsIdentity) {
  common::Rng rng(2);
  const Pose2 identity;
  for (int i = 0; i < 2000; ++i) {
    const Pose2 p = RandomPose(rng);
    ExpectPoseNear(p.Compose(p.Inverse()), identity, kTol);
    ExpectPoseNear(p.Inverse().Compose(p), identity, kTol);
    ExpectPoseNear(p.Inverse().Inverse(), p, kTol);
  }
}

TEST(PoseTest, TransformAndInverseTransformRoundTrip) {
  common::Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Pose2 p = RandomPose(rng);
    const Vec2 q{rng.Uniform(-10.0, 10.0), rng.Uniform(-10.0, 10.0)};
    const Vec2 a = p.InverseTransform(p.Transform(q));
    EXPECT_NEAR(a.x, q.x, kTol);
    EXPECT_NEAR(a.y, q.y, kTol);
    const Vec2 b = p.Transform(p.InverseTransform(q));
    EXPECT_NEAR(b.x, q.x, kTol);
    EXPECT_NEAR(b.y, q.y, kTol);
    // InverseTransform agrees with the inverse pose's Transform.
    const Vec2 c = p.Inverse().Transform(q);
    const Vec2 d = p.InverseTransform(q);
    EXPECT_NEAR(c.x, d.x, kTol);
    EXPECT_NEAR(c.y, d.y, kTol);
    // Transform preserves distances; Rotate preserves the norm.
    const Vec2 q2{rng.Uniform(-10.0, 10.0), rng.Uniform(-10.0, 10.0)};
    EXPECT_NEAR((p.Transform(q) - p.Transform(q2)).Norm(), (q - q2).Norm(), kTol);
    EXPECT_NEAR(p.Rotate(q).Norm(), q.Norm(), kTol);
  }
}

TEST(PoseTest, ComposeIsAssociativeAndMatchesTransform) {
  common::Rng rng(4);
  for (int i = 0; i < 2000; ++i) {
    const Pose2 a = RandomPose(rng), b = RandomPose(rng), c = RandomPose(rng);
    ExpectPoseNear(a.Compose(b).Compose(c), a.Compose(b.Compose(c)), 1e-8);
    const Vec2 q{rng.Uniform(-5.0, 5.0), rng.Uniform(-5.0, 5.0)};
    const Vec2 lhs = a.Compose(b).Transform(q);
    const Vec2 rhs = a.Transform(b.Transform(q));
    EXPECT_NEAR(lhs.x, rhs.x, 1e-8);
    EXPECT_NEAR(lhs.y, rhs.y, 1e-8);
    const Pose2 ab = a.Compose(b);
    EXPECT_GT(ab.yaw, -M_PI);
    EXPECT_LE(ab.yaw, M_PI);
  }
}

TEST(PoseTest, RelativeExpressesOtherInThisFrame) {
  common::Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    const Pose2 a = RandomPose(rng), b = RandomPose(rng);
    const Pose2 rel = a.Relative(b);
    ExpectPoseNear(a.Compose(rel), b, 1e-8);
    const Vec2 pos = a.InverseTransform(b.Position());
    EXPECT_NEAR(rel.x, pos.x, 1e-8);
    EXPECT_NEAR(rel.y, pos.y, 1e-8);
    EXPECT_LE(AngleDiff(rel.yaw, b.yaw - a.yaw), 1e-9);
    ExpectPoseNear(a.Relative(a), Pose2{}, 1e-9);
  }
  // A known case: b is 1 m to the left of a robot facing +y.
  const Pose2 rel = Pose2{0.0, 0.0, M_PI / 2}.Relative({-1.0, 0.0, M_PI / 2});
  ExpectPoseNear(rel, {0.0, 1.0, 0.0}, kTol);
}

TEST(Vec2Test, Arithmetic) {
  const Vec2 a{3.0, 4.0}, b{-1.0, 2.0};
  EXPECT_DOUBLE_EQ(a.Norm(), 5.0);
  EXPECT_DOUBLE_EQ(a.SquaredNorm(), 25.0);
  EXPECT_DOUBLE_EQ(a.Dot(b), 5.0);
  EXPECT_DOUBLE_EQ(a.Cross(b), 10.0);
  EXPECT_DOUBLE_EQ((a + b).x, 2.0);
  EXPECT_DOUBLE_EQ((a - b).y, 2.0);
  EXPECT_DOUBLE_EQ((a * 2.0).y, 8.0);
}

TEST(ClampNormTest, KeepsPointsWithinTheRadius) {
  for (const Vec2 p : {Vec2{0.0, 0.0}, Vec2{3.0, -4.0}, Vec2{-1e-300, 5e-324}, Vec2{0.0, -5.0}}) {
    const Vec2 c = ClampNorm(p, 5.0);
    EXPECT_EQ(c.x, p.x);
    EXPECT_EQ(c.y, p.y);
  }
}

// Every finite point, however far, comes back at the radius in its own direction: the
// squares of 1e200 overflow, and a point at 1.7e308 overflows even its own norm.
TEST(ClampNormTest, FarPointsKeepTheirDirectionWithoutOverflow) {
  const double max = std::numeric_limits<double>::max();
  for (double scale : {6.0, 1e3, 1e100, 1e154, 1e200, 1e300, max}) {
    for (int k = 0; k < 16; ++k) {
      const double a = -M_PI + k * (2.0 * M_PI / 16) + 0.1;
      const Vec2 p{std::cos(a) * scale, std::sin(a) * scale};
      const Vec2 c = ClampNorm(p, 5.0);
      ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y)) << scale << " " << a;
      EXPECT_NEAR(c.Norm(), 5.0, 1e-12) << scale << " " << a;
      EXPECT_LT(AngleDiff(std::atan2(c.y, c.x), a), 1e-12) << scale << " " << a;
    }
  }
  const Vec2 axis = ClampNorm({max, 0.0}, 2.0);
  EXPECT_EQ(axis.x, 2.0);
  EXPECT_EQ(axis.y, 0.0);
  const Vec2 corner = ClampNorm({-max, max}, 1.0);
  EXPECT_NEAR(corner.x, -M_SQRT1_2, 1e-15);
  EXPECT_NEAR(corner.y, M_SQRT1_2, 1e-15);
}

}  // namespace
}  // namespace mirage::geometry
