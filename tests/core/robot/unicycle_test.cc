#include "core/robot/unicycle.h"

#include <cmath>
#include <limits>

#include "absl/status/status.h"
#include "core/common/rng.h"
#include "core/geometry/pose.h"
#include "gtest/gtest.h"

namespace mirage::robot {
namespace {

using geometry::NormalizeAngle;
using geometry::Pose2;

// Small forward-Euler steps of the unicycle ODE, for comparison with the exact integration.
Pose2 EulerIntegrate(Pose2 p, Twist v, double dt, int steps) {
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) {
    const double yaw = p.yaw + 0.5 * v.w * h;  // midpoint heading
    p.x += v.v * h * std::cos(yaw);
    p.y += v.v * h * std::sin(yaw);
    p.yaw += v.w * h;
  }
  p.yaw = NormalizeAngle(p.yaw);
  return p;
}

void ExpectPoseNear(const Pose2& a, const Pose2& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(NormalizeAngle(a.yaw - b.yaw), 0.0, tol);
}

TEST(IntegrateTest, StraightLine) {
  const Pose2 start{1.0, -2.0, 0.6};
  const Pose2 end = Integrate(start, {0.8, 0.0}, 2.5);
  EXPECT_NEAR(end.x, 1.0 + 2.0 * std::cos(0.6), 1e-12);
  EXPECT_NEAR(end.y, -2.0 + 2.0 * std::sin(0.6), 1e-12);
  EXPECT_NEAR(end.yaw, 0.6, 1e-15);
  // Reverse.
  const Pose2 back = Integrate(start, {-0.4, 0.0}, 1.0);
  EXPECT_NEAR(back.x, 1.0 - 0.4 * std::cos(0.6), 1e-12);
  EXPECT_NEAR(back.y, -2.0 - 0.4 * std::sin(0.6), 1e-12);
}

TEST(IntegrateTest, TurnInPlace) {
  const Pose2 end = Integrate({1.0, 1.0, 3.0}, {0.0, 1.0}, 0.5);
  EXPECT_DOUBLE_EQ(end.x, 1.0);
  EXPECT_DOUBLE_EQ(end.y, 1.0);
  EXPECT_NEAR(end.yaw, NormalizeAngle(3.5), 1e-12);
  EXPECT_GT(end.yaw, -M_PI);
  EXPECT_LE(end.yaw, M_PI);
}

TEST(IntegrateTest, QuarterAndFullCircle) {
  // Radius 2 m, counter-clockwise from the origin facing +x: centre (0, 2).
  const double r = 2.0, w = 0.5, v = r * w;
  const Pose2 quarter = Integrate({}, {v, w}, (M_PI / 2) / w);
  ExpectPoseNear(quarter, {2.0, 2.0, M_PI / 2}, 1e-12);
  const Pose2 full = Integrate({}, {v, w}, 2.0 * M_PI / w);
  ExpectPoseNear(full, {0.0, 0.0, 0.0}, 1e-12);
  // Clockwise.
  const Pose2 cw = Integrate({}, {v, -w}, (M_PI / 2) / w);
  ExpectPoseNear(cw, {2.0, -2.0, -M_PI / 2}, 1e-12);
}

TEST(IntegrateTest, ArcsMatchTheClosedFormCircleAndEuler) {
  common::Rng rng(1);
  for (int trial = 0; trial < 300; ++trial) {
    const Pose2 start{rng.Uniform(-5.0, 5.0), rng.Uniform(-5.0, 5.0), rng.Uniform(-M_PI, M_PI)};
    const Twist tw{rng.Uniform(-0.5, 2.0), rng.Uniform(-3.0, 3.0)};
    if (std::abs(tw.w) < 0.05) continue;
    const double dt = rng.Uniform(0.01, 2.0);
    const Pose2 end = Integrate(start, tw, dt);
    // The centre of curvature is r to the left; the pose stays on that circle with the
    // heading tangent to it.
    const double r = tw.v / tw.w;
    const geometry::Vec2 centre{start.x - r * std::sin(start.yaw),
                                start.y + r * std::cos(start.yaw)};
    const geometry::Vec2 expected{centre.x + r * std::sin(start.yaw + tw.w * dt),
                                  centre.y - r * std::cos(start.yaw + tw.w * dt)};
    EXPECT_NEAR(end.x, expected.x, 1e-9) << "trial " << trial;
    EXPECT_NEAR(end.y, expected.y, 1e-9) << "trial " << trial;
    EXPECT_NEAR((end.Position() - centre).Norm(), std::abs(r), 1e-9);
    EXPECT_NEAR(NormalizeAngle(end.yaw - start.yaw - tw.w * dt), 0.0, 1e-9);
    ExpectPoseNear(end, EulerIntegrate(start, tw, dt, 20000), 1e-6);
  }
}

TEST(IntegrateTest, TinyTurnRateIsContinuous) {
  // Around the |w dt| < 1e-9 switch the two formulas agree. Just above it the arc formula
  // r * (sin(a + dyaw) - sin(a)) loses digits to cancellation (about 1e-16 / |w dt| of the
  // distance driven), hence the loose tolerance.
  const Pose2 start{0.3, 0.4, 1.0};
  for (double w : {1e-12, 5e-10, 2e-9, 1e-8, 1e-6}) {
    const Pose2 end = Integrate(start, {1.0, w}, 1.0);
    ExpectPoseNear(end, EulerIntegrate(start, {1.0, w}, 1.0, 100), 1e-7);
  }
}

TEST(LimitsTest, ClampIntoBounds) {
  const Limits limits;
  const Twist a = limits.Clamp({5.0, -9.0});
  EXPECT_DOUBLE_EQ(a.v, 2.0);
  EXPECT_DOUBLE_EQ(a.w, -3.14);
  const Twist b = limits.Clamp({-3.0, 9.0});
  EXPECT_DOUBLE_EQ(b.v, -0.5);
  EXPECT_DOUBLE_EQ(b.w, 3.14);
  const Twist c = limits.Clamp({0.3, 0.2});
  EXPECT_DOUBLE_EQ(c.v, 0.3);
  EXPECT_DOUBLE_EQ(c.w, 0.2);
}

TEST(LimitsTest, StepRespectsAccelerationAndBounds) {
  common::Rng rng(2);
  Limits limits;
  limits.linear_accel = 1.5;
  limits.angular_accel = 4.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Twist current = limits.Clamp({rng.Uniform(-1.0, 3.0), rng.Uniform(-4.0, 4.0)});
    const Twist target{rng.Uniform(-5.0, 5.0), rng.Uniform(-8.0, 8.0)};
    const double dt = rng.Uniform(0.001, 0.2);
    const Twist next = limits.Step(current, target, dt);
    const double eps = 1e-12;
    ASSERT_LE(std::abs(next.v - current.v), limits.linear_accel * dt + eps);
    ASSERT_LE(std::abs(next.w - current.w), limits.angular_accel * dt + eps);
    ASSERT_GE(next.v, limits.v_min - eps);
    ASSERT_LE(next.v, limits.v_max + eps);
    ASSERT_LE(std::abs(next.w), limits.w_max + eps);
    // It moves towards the clamped target: either reaches it or takes a full step.
    const Twist goal = limits.Clamp(target);
    const bool v_reached = std::abs(next.v - goal.v) < 1e-12;
    const bool v_full = std::abs(std::abs(next.v - current.v) - limits.linear_accel * dt) < 1e-12;
    EXPECT_TRUE(v_reached || v_full);
    EXPECT_LE(std::abs(next.v - goal.v), std::abs(current.v - goal.v) + 1e-12);
    const bool w_reached = std::abs(next.w - goal.w) < 1e-12;
    const bool w_full = std::abs(std::abs(next.w - current.w) - limits.angular_accel * dt) < 1e-12;
    EXPECT_TRUE(w_reached || w_full);
  }
}

TEST(LimitsTest, StepKnownValues) {
  const Limits limits;  // accel 2.0 / 6.0
  const Twist a = limits.Step({0.0, 0.0}, {1.0, 1.0}, 0.1);
  EXPECT_NEAR(a.v, 0.2, 1e-12);
  EXPECT_NEAR(a.w, 0.6, 1e-12);
  const Twist b = limits.Step({0.95, 0.9}, {1.0, 1.0}, 0.1);
  EXPECT_DOUBLE_EQ(b.v, 1.0);
  EXPECT_DOUBLE_EQ(b.w, 1.0);
  // A target beyond the bounds stops at the bound.
  const Twist c = limits.Step({1.9, 3.0}, {10.0, 10.0}, 0.1);
  EXPECT_DOUBLE_EQ(c.v, 2.0);
  EXPECT_DOUBLE_EQ(c.w, 3.14);
}

TEST(LimitsTest, ValidateAcceptsDefaultsAndRejectsBadLimits) {
  EXPECT_TRUE(Limits().Validate().ok());
  Limits forward_only;
  forward_only.v_min = 0.0;
  EXPECT_TRUE(forward_only.Validate().ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto invalid = [](Limits l) { return l.Validate().code() == absl::StatusCode::kInvalidArgument; };
  Limits l;
  l = Limits();
  l.v_min = 0.1;
  EXPECT_TRUE(invalid(l));
  l = Limits();
  l.v_max = 0.0;
  EXPECT_TRUE(invalid(l));
  l = Limits();
  l.v_max = -1.0;
  EXPECT_TRUE(invalid(l));
  l = Limits();
  l.w_max = 0.0;
  EXPECT_TRUE(invalid(l));
  l = Limits();
  l.linear_accel = -1.0;
  EXPECT_TRUE(invalid(l));
  l = Limits();
  l.angular_accel = 0.0;
  EXPECT_TRUE(invalid(l));
  for (double bad : {nan, inf, -inf}) {
    l = Limits();
    l.v_min = bad;
    EXPECT_TRUE(invalid(l));
    l = Limits();
    l.v_max = bad;
    EXPECT_TRUE(invalid(l));
    l = Limits();
    l.w_max = bad;
    EXPECT_TRUE(invalid(l));
    l = Limits();
    l.linear_accel = bad;
    EXPECT_TRUE(invalid(l));
    l = Limits();
    l.angular_accel = bad;
    EXPECT_TRUE(invalid(l));
  }
}

TEST(UnicycleTest, StartsAtRestAndReachesTheTarget) {
  const Limits limits;
  Unicycle robot(limits, {1.0, 2.0, 0.5});
  EXPECT_DOUBLE_EQ(robot.velocity().v, 0.0);
  EXPECT_DOUBLE_EQ(robot.velocity().w, 0.0);
  EXPECT_DOUBLE_EQ(robot.pose().x, 1.0);
  const Twist target{1.0, -1.2};
  const double dt = 0.02;
  // v needs 1.0 / 2.0 = 0.5 s = 25 steps, w 1.2 / 6.0 = 0.2 s = 10 steps.
  for (int i = 0; i < 24; ++i) robot.Step(target, dt);
  EXPECT_LT(robot.velocity().v, target.v);
  EXPECT_DOUBLE_EQ(robot.velocity().w, target.w);
  robot.Step(target, dt);
  robot.Step(target, dt);
  EXPECT_NEAR(robot.velocity().v, target.v, 1e-12);
  EXPECT_NEAR(robot.velocity().w, target.w, 1e-12);
  // Once at the target speed, a step follows the exact arc.
  const Pose2 before = robot.pose();
  robot.Step(target, dt);
  ExpectPoseNear(robot.pose(), Integrate(before, target, dt), 1e-12);
}

TEST(UnicycleTest, StepAppliesTheNewVelocityThenIntegrates) {
  common::Rng rng(3);
  const Limits limits;
  Unicycle robot(limits, {});
  for (int i = 0; i < 500; ++i) {
    const Twist cmd{rng.Uniform(-1.0, 3.0), rng.Uniform(-4.0, 4.0)};
    const Twist old_velocity = robot.velocity();
    const Pose2 old_pose = robot.pose();
    robot.Step(cmd, 0.05);
    const Twist expected_velocity = limits.Step(old_velocity, cmd, 0.05);
    EXPECT_DOUBLE_EQ(robot.velocity().v, expected_velocity.v);
    EXPECT_DOUBLE_EQ(robot.velocity().w, expected_velocity.w);
    ExpectPoseNear(robot.pose(), Integrate(old_pose, expected_velocity, 0.05), 1e-12);
  }
}

}  // namespace
}  // namespace mirage::robot
