// The MuJoCo Jackal against its own numbers: the speed it reaches and how fast, turning in
// place (slip in the encoders, not in the true pose), contact where the geometry says, for
// the chassis and for a wheel alone (a graze the chassis-only box misses), determinism, and
// refusals of bad input.
#include "core/sim/physics_robot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "core/sim/barn_metric.h"

namespace mirage::sim {
namespace {

constexpr double kPeriod = 0.05;  // the control period the simulator is driven at

std::unique_ptr<PhysicsRobot> Make(const std::vector<geometry::Circle>& obstacles,
                                   const JackalConfig& config = JackalConfig{}) {
  absl::StatusOr<std::unique_ptr<PhysicsRobot>> robot =
      PhysicsRobot::Create(config, obstacles, geometry::Pose2{}, 1);
  EXPECT_TRUE(robot.ok()) << robot.status();
  return robot.ok() ? *std::move(robot) : nullptr;
}

// Speeds are measured as each control period's displacement: the chassis centre also rocks on
// the tyres (pitch) when the drive accelerates, which the instantaneous velocity shows.
TEST(PhysicsRobotTest, AStraightRunReachesTheCommandedSpeedWithinTheAccelerationLimit) {
  std::unique_ptr<PhysicsRobot> robot = Make({});
  ASSERT_NE(robot, nullptr);
  for (int k = 0; k < 4; ++k) robot->Step({0.0, 0.0}, kPeriod);  // settle on the tyres
  const double accel = robot->config().limits.linear_accel;
  const double x0 = robot->pose().x;
  double x = x0, speed = 0.0;
  for (int k = 1; k <= 60; ++k) {  // 3 s at 1 m/s
    robot->Step({1.0, 0.0}, kPeriod);
    speed = (robot->pose().x - x) / kPeriod;
    x = robot->pose().x;
    // Never faster than the drive's ramp allows, with 5 cm/s for the tyres' compliance.
    EXPECT_LE(speed, std::min(1.0, accel * k * kPeriod) + 0.05) << "t " << robot->t();
  }
  EXPECT_NEAR(speed, 1.0, 0.02);
  EXPECT_NEAR(robot->velocity().v, 1.0, 0.02);
  const geometry::Pose2 p = robot->pose();
  EXPECT_NEAR(p.yaw, 0.0, 0.01);
  EXPECT_NEAR(p.y, 0.0, 0.01);
  // 0.5 s of ramp at 2 m/s^2 (0.25 m), then 2.5 s at 1 m/s.
  EXPECT_NEAR(p.x - x0, 2.75, 0.08);
  // Going straight the encoders are right: odometry within 2% of the truth.
  EXPECT_NEAR(robot->odometry_pose().x - x0, p.x - x0, 0.02 * (p.x - x0));
  EXPECT_TRUE(robot->contact().part.empty());
}

TEST(PhysicsRobotTest, ATurnInPlaceTurnsInPlaceAndItsSlipShowsInTheEncoders) {
  std::unique_ptr<PhysicsRobot> robot = Make({});
  ASSERT_NE(robot, nullptr);
  double turned = 0.0;
  for (int k = 0; k < 60; ++k) {  // 3 s at 1 rad/s
    const double before = robot->pose().yaw;
    robot->Step({0.0, 1.0}, kPeriod);
    turned += geometry::NormalizeAngle(robot->pose().yaw - before);
  }
  const geometry::Pose2 p = robot->pose();
  EXPECT_LT(std::hypot(p.x, p.y), 0.03) << "the centre wandered to (" << p.x << ", " << p.y << ")";
  // The drive's 1.5 x track makes up for most of the slip: about 0.8 of the command.
  EXPECT_GT(turned, 1.8);
  EXPECT_LT(turned, 3.0);
  // The wheels spin for the multiplied track: the encoders alone see a faster turn than the
  // chassis makes (the skid), the gyro the true one.
  const double truth = robot->velocity().w;
  EXPECT_GT(robot->encoder_velocity().w, 1.2 * truth);
  EXPECT_NEAR(robot->odometry_velocity().w, truth, 1e-9);
  EXPECT_NEAR(robot->odometry_pose().yaw, p.yaw, 0.02);
}

// A cylinder of radius 0.075 m at (1, 0): the chassis's front face (0.21 m ahead of the
// centre) meets it when the robot is at x = 1 - 0.075 - 0.21 = 0.715.
TEST(PhysicsRobotTest, ADriveIntoACylinderTouchesWhereTheChassisMeetsIt) {
  const std::vector<geometry::Circle> obstacles = {{{1.0, 0.0}, 0.075}};
  std::unique_ptr<PhysicsRobot> robot = Make(obstacles);
  ASSERT_NE(robot, nullptr);
  for (int k = 0; k < 80 && robot->contact().part.empty(); ++k) robot->Step({0.5, 0.0}, kPeriod);
  const PhysicsContact& c = robot->contact();
  ASSERT_EQ(c.part, "chassis");
  EXPECT_EQ(c.obstacle, 0);
  EXPECT_NEAR(c.pose.x, 0.715, 0.01);
  // The kinematic outline agrees at the same place, and names the same part.
  const RobotOutline jackal = JackalOutline(OutlineKind::kJackal);
  EXPECT_EQ(FirstContactPart(jackal, {c.pose.x + 0.01, c.pose.y, c.pose.yaw}, obstacles), 0);
  EXPECT_FALSE(Collides(jackal, {c.pose.x - 0.01, c.pose.y, c.pose.yaw}, obstacles));
}

// A cylinder beside the path that only the front-left wheel reaches: its edge is 0.198 m to
// the left, past the chassis (0.155 m) and inside the wheel's outer face (0.208 m). The wheel's
// front (0.229 m ahead at axle height) meets the cylinder where the wheel's outer face crosses
// it, x = 1 - sqrt(0.075^2 - 0.065^2) = 0.9626, so at robot x = 0.7336. The chassis-only
// collision box never touches it.
TEST(PhysicsRobotTest, AWheelOnlyGrazeIsAContactThatTheChassisBoxMisses) {
  const std::vector<geometry::Circle> obstacles = {{{1.0, 0.2728}, 0.075}};
  std::unique_ptr<PhysicsRobot> robot = Make(obstacles);
  ASSERT_NE(robot, nullptr);
  const RobotOutline chassis = JackalOutline(OutlineKind::kChassis);
  const RobotOutline jackal = JackalOutline(OutlineKind::kJackal);
  bool box_touched = false;
  for (int k = 0; k < 80 && robot->contact().part.empty(); ++k) {
    robot->Step({0.5, 0.0}, kPeriod);
    box_touched = box_touched || Collides(chassis, robot->pose(), obstacles);
  }
  const PhysicsContact& c = robot->contact();
  ASSERT_EQ(c.part, "wheel_fl");
  EXPECT_NEAR(c.pose.x, 0.7336, 0.01);
  EXPECT_FALSE(box_touched);
  // The kinematic whole-Jackal outline sees the same wheel touch it, within a centimetre (its
  // wheel is the cylinder's plan rectangle, whose front corner reaches 4 mm further).
  const int part = FirstContactPart(jackal, {c.pose.x + 0.01, c.pose.y, c.pose.yaw}, obstacles);
  ASSERT_GE(part, 0);
  EXPECT_EQ(jackal.parts[part].name, "wheel_fl");
  EXPECT_FALSE(Collides(jackal, {c.pose.x - 0.01, c.pose.y, c.pose.yaw}, obstacles));
}

TEST(PhysicsRobotTest, TheSameCommandsGiveTheSameRunBitForBit) {
  const std::vector<geometry::Circle> obstacles = {{{2.0, 0.5}, 0.075}, {{1.5, -0.6}, 0.075}};
  JackalConfig config;
  config.gyro_noise_std = 0.01;
  std::unique_ptr<PhysicsRobot> a = Make(obstacles, config);
  std::unique_ptr<PhysicsRobot> b = Make(obstacles, config);
  ASSERT_TRUE(a && b);
  for (int k = 0; k < 60; ++k) {
    const robot::Twist cmd{0.8, std::sin(0.1 * k)};
    a->Step(cmd, kPeriod);
    b->Step(cmd, kPeriod);
    ASSERT_EQ(a->pose().x, b->pose().x) << k;
    ASSERT_EQ(a->pose().yaw, b->pose().yaw) << k;
    ASSERT_EQ(a->odometry_pose().x, b->odometry_pose().x) << k;
  }
}

TEST(PhysicsRobotTest, RefusesBadInput) {
  JackalConfig bad;
  bad.timestep = 0.0;
  EXPECT_EQ(PhysicsRobot::Create(bad, {}, {}, 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  bad = JackalConfig{};
  bad.wheel_y = 0.1;  // inside the chassis
  EXPECT_EQ(PhysicsRobot::Create(bad, {}, {}, 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(PhysicsRobot::Create(JackalConfig{}, {}, {nan, 0.0, 0.0}, 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(PhysicsRobot::Create(JackalConfig{}, {{{1.0, nan}, 0.1}}, {}, 1).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mirage::sim
