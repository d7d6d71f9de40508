// The MuJoCo Jackal against its own numbers: the speed it reaches and how fast, turning in
// place (slip in the encoders, not in the true pose), contact where the geometry says, for
// the chassis and for a wheel alone (a graze the chassis-only box misses), determinism,
// refusals of bad input, and why the integrator is the implicit one.
#include "core/sim/physics_robot.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/sim/barn_metric.h"
#include "core/sim/jackal_model.h"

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
// Odometry drifts with slip: a fast slalom (1.5 m/s, turning +-1.5 rad/s) skids sideways in
// every turn, which the encoders and the gyro cannot see - the odometry's position parts from
// the truth, steadily, while a slow straight run keeps it (2 % above).
TEST(PhysicsRobotTest, AFastSlalomsSlipMakesTheOdometryDriftFromTheTruth) {
  std::unique_ptr<PhysicsRobot> robot = Make({});
  ASSERT_NE(robot, nullptr);
  double drift_10s = 0.0;
  for (int k = 0; k < 400; ++k) {  // 20 s
    const double t = k * kPeriod;
    robot->Step({1.5, 1.5 * std::sin(1.2 * t)}, kPeriod);
    if (k == 199) {
      drift_10s = std::hypot(robot->odometry_pose().x - robot->pose().x,
                             robot->odometry_pose().y - robot->pose().y);
    }
  }
  const geometry::Pose2 truth = robot->pose(), odom = robot->odometry_pose();
  const double drift = std::hypot(odom.x - truth.x, odom.y - truth.y);
  EXPECT_GT(drift, 0.1) << drift << " m after 20 s";  // 0.21 m when written (0.16 at 10 s)
  EXPECT_GT(drift, drift_10s) << "it accumulates: " << drift_10s << " m at 10 s";
  EXPECT_LT(std::abs(geometry::NormalizeAngle(odom.yaw - truth.yaw)), 0.05) << "the gyro's yaw";
}

TEST(PhysicsRobotTest, ADriveIntoACylinderTouchesWhereTheChassisMeetsIt) {
  const std::vector<geometry::Circle> obstacles = {{{1.0, 0.0}, 0.075}};
  std::unique_ptr<PhysicsRobot> robot = Make(obstacles);
  ASSERT_NE(robot, nullptr);
  for (int k = 0; k < 80 && robot->contact().part.empty(); ++k) robot->Step({0.5, 0.0}, kPeriod);
  const PhysicsContact& c = robot->contact();
  ASSERT_EQ(c.part, "chassis");
  EXPECT_EQ(c.obstacle, 0);
  EXPECT_NEAR(c.pose.x, 0.715, 0.01);
  // And when: 0.25 s on the 2 m/s^2 ramp to 0.5 m/s (0.0625 m), then the remaining 0.6525 m at
  // 0.5 m/s - 1.555 s, to 50 ms (the tyres' compliance, the 2 ms steps).
  EXPECT_NEAR(c.t, 1.555, 0.05);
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
  EXPECT_NEAR(c.t, 0.25 + (0.7336 - 0.0625) / 0.5, 0.05);  // as the chassis' drive above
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

// The Jackal's MJCF with another integrator and step, loaded; nullptr if it does not load.
mjModel* LoadWith(const JackalConfig& config, const char* integrator) {
  std::string xml = JackalMjcf(config, {});
  const std::string from = "integrator=\"implicit\"";
  const size_t at = xml.find(from);
  if (at == std::string::npos) return nullptr;
  xml.replace(at, from.size(), std::string("integrator=\"") + integrator + "\"");
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, "j.xml", static_cast<int>(xml.size())) != 0) return nullptr;
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, "j.xml")], xml.data(), xml.size());
  char error[512] = "";
  mjModel* m = mj_loadXML("j.xml", &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  return m;
}

// Largest wheel-speed error (rad/s) over the last second of 3 s of a turn in place at wheel
// speeds of +-5 rad/s; infinity when the state went non-finite.
double WheelServoError(const JackalConfig& config, const char* integrator) {
  mjModel* m = LoadWith(config, integrator);
  if (m == nullptr) return -1.0;
  mjData* d = mj_makeData(m);
  double worst = 0.0;
  const int steps = static_cast<int>(3.0 / config.timestep);
  for (int i = 0; i < steps; ++i) {
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = (a % 2 == 0) ? 5.0 : -5.0;
    mj_step(m, d);
    for (int k = 0; k < m->nv; ++k) {
      if (!std::isfinite(d->qvel[k])) worst = std::numeric_limits<double>::infinity();
    }
    if (i >= steps - static_cast<int>(1.0 / config.timestep) && std::isfinite(worst)) {
      for (int a = 0; a < m->nu; ++a) {
        const int dof = m->jnt_dofadr[m->actuator_trnid[2 * a]];
        worst = std::max(worst, std::abs(d->qvel[dof] - d->ctrl[a]));
      }
    }
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return worst;
}

// Why the implicit integrator (docs/physics.md): explicit Euler takes the velocity servo's
// damping explicitly, stable only while dt < 2 I / kv - 0.23 ms for a bare wheel (I = 0.0023
// kg m^2, kv = 20 N m s) - so at 2 ms the bare wheels oscillate against their torque limit;
// the implicit integrator holds them at any step. The motors' armature (0.05 kg m^2) raises
// Euler's bound to about 5 ms, so it is a modelling choice (docs/physics.md), not a crutch.
TEST(PhysicsRobotTest, ExplicitEulerOscillatesTheBareWheelServosWhereImplicitHoldsThem) {
  JackalConfig bare;
  bare.wheel_armature = 0.0;
  const JackalConfig shipped;
  ASSERT_EQ(shipped.timestep, 0.002);
  const double implicit_bare = WheelServoError(bare, "implicit");
  const double euler_bare = WheelServoError(bare, "Euler");
  EXPECT_LT(implicit_bare, 1.0);
  EXPECT_GT(euler_bare, 4.0) << "+-5 rad/s commanded";
  EXPECT_LT(WheelServoError(shipped, "implicit"), 1.0);
  EXPECT_LT(WheelServoError(shipped, "Euler"), 1.0) << "the armature steadies Euler too";
}

}  // namespace
}  // namespace mirage::sim
