// The robot's predicted state when a remote command applies, and the scan moved there.
#include "core/remote/prediction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/rng.h"
#include "core/geometry/shapes.h"
#include "core/sim/lidar_simulator.h"

namespace mirage::remote {
namespace {

using geometry::Pose2;
using geometry::Vec2;

TEST(PredictTest, AConstantArcIsTheClosedFormArc) {
  const robot::Twist v{0.6, 0.4};
  const PredictedState s = Predict(v, {{v, 0.3}, {v, 0.45}}, robot::Limits{});
  const double t = 0.75, r = v.v / v.w;
  EXPECT_NEAR(s.pose.x, r * std::sin(v.w * t), 1e-9);
  EXPECT_NEAR(s.pose.y, r * (1.0 - std::cos(v.w * t)), 1e-9);
  EXPECT_NEAR(s.pose.yaw, v.w * t, 1e-9);
  EXPECT_DOUBLE_EQ(s.velocity.v, v.v);
  EXPECT_DOUBLE_EQ(s.velocity.w, v.w);
}

// The kinematic simulator's robot (sim/episode: the unicycle within the limits, 10 slices per
// 50 ms period) driven by the commands in flight ends where the prediction says, to the
// odometry's precision - including the acceleration from rest and a change of command.
TEST(PredictTest, MatchesTheKinematicRobotDrivenByTheSameCommands) {
  const robot::Limits limits;
  const std::vector<robot::Twist> cmds = {{0.8, 0.0},  {0.8, 0.0},  {0.8, 1.2}, {0.5, 1.2},
                                          {0.5, -0.6}, {1.0, -0.6}, {1.0, 0.0}};
  robot::Unicycle robot(limits, Pose2{});
  std::vector<TimedCommand> in_flight;
  for (const robot::Twist& c : cmds) {
    for (int k = 0; k < 10; ++k) robot.Step(c, 0.005);
    in_flight.push_back({c, 0.05});
  }
  const PredictedState s = Predict(robot::Twist{}, in_flight, limits);
  EXPECT_NEAR(s.pose.x, robot.pose().x, 1e-12);
  EXPECT_NEAR(s.pose.y, robot.pose().y, 1e-12);
  EXPECT_NEAR(s.pose.yaw, robot.pose().yaw, 1e-12);
  EXPECT_NEAR(s.velocity.v, robot.velocity().v, 1e-12);
  EXPECT_GT(s.pose.x, 0.1);  // it moved
}

TEST(PredictTest, NothingInFlightIsTheScanFrame) {
  const PredictedState s = Predict({0.5, 0.2}, {}, robot::Limits{});
  EXPECT_EQ(s.pose.x, 0.0);
  EXPECT_EQ(s.pose.y, 0.0);
  EXPECT_EQ(s.pose.yaw, 0.0);
  EXPECT_EQ(s.velocity.v, 0.5);
}

planning::Scan ScanOf(const geometry::LidarSpec& spec, const Pose2& robot,
                      const std::vector<geometry::Circle>& world) {
  const sim::LidarSimulator lidar(spec, 0.0);
  common::Rng rng(1);
  planning::Scan scan{spec, {}};
  lidar.Scan(robot, world, rng, &scan.ranges);
  return scan;
}

// A BARN-like world: posts of 7.5 cm radius scattered ahead and around, and a wall of touching
// posts on the left.
std::vector<geometry::Circle> World() {
  std::vector<geometry::Circle> world;
  common::Rng rng(7);
  for (int i = 0; i < 25; ++i) {
    world.push_back({{rng.Uniform(-1.5, 4.0), rng.Uniform(-2.5, 2.5)}, 0.075});
  }
  for (double x = -1.0; x < 4.0; x += 0.15) world.push_back({{x, 1.2}, 0.075});
  // Keep the robot's two poses clear.
  std::vector<geometry::Circle> clear;
  for (const geometry::Circle& c : world) {
    if (c.centre.Norm() > 0.6 && (c.centre - Vec2{0.3, 0.05}).Norm() > 0.6) clear.push_back(c);
  }
  return clear;
}

// Away from occlusion edges (where the new pose sees what the old one could not), the moved scan
// is the scan simulated at the new pose.
TEST(MoveScanTest, MatchesTheScanSimulatedAtThePredictedPose) {
  for (double range_max : {2.5, 30.0}) {
    const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(range_max);
    const std::vector<geometry::Circle> world = World();
    const Pose2 moved_to{0.3, 0.05, 0.12};
    const planning::Scan before = ScanOf(spec, Pose2{}, world);
    const planning::Scan truth = ScanOf(spec, moved_to, world);
    const planning::Scan moved = MoveScan(before, moved_to);
    ASSERT_EQ(moved.ranges.size(), truth.ranges.size());
    int compared = 0, agree = 0;
    for (int i = 3; i + 3 < spec.beams; ++i) {
      const float t = truth.ranges[static_cast<size_t>(i)];
      if (!std::isfinite(t) || t > range_max - 0.2) continue;
      bool smooth = true;  // no occlusion edge near this beam in the truth
      for (int k = -3; k <= 3; ++k) {
        const float n = truth.ranges[static_cast<size_t>(i + k)];
        smooth = smooth && std::isfinite(n) && std::abs(n - t) < 0.05;
      }
      if (!smooth) continue;
      ++compared;
      if (std::abs(moved.ranges[static_cast<size_t>(i)] - t) < 0.02) ++agree;
    }
    EXPECT_GT(compared, 100) << range_max;
    EXPECT_GE(agree, 0.95 * compared) << agree << " of " << compared << ", range_max " << range_max;
  }
}

// Property: moving never invents obstacles in free space. Every return of a moved scan lies on
// a real surface, or on the chord between two returns less than kSurfaceGap apart (a gap the
// robot, 0.46 m wide, cannot use anyway): within kSurfaceGap / 2 of a post.
TEST(MoveScanTest, EveryReturnLiesOnOrBetweenRealSurfaces) {
  const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  common::Rng rng(3);
  int returns = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<geometry::Circle> world = World();
    const Pose2 to{rng.Uniform(0.0, 0.3), rng.Uniform(-0.05, 0.05), rng.Uniform(-0.3, 0.3)};
    const planning::Scan moved = MoveScan(ScanOf(spec, Pose2{}, world), to);
    const Pose2 sensor = spec.SensorPose(to);
    for (int i = 0; i < spec.beams; ++i) {
      const double r = moved.ranges[static_cast<size_t>(i)];
      if (!std::isfinite(r)) continue;
      ++returns;
      const double a = spec.BeamAngle(i);
      const Vec2 p = sensor.Transform({r * std::cos(a), r * std::sin(a)});
      double nearest = INFINITY;
      for (const geometry::Circle& c : world) {
        nearest = std::min(nearest, (p - c.centre).Norm() - c.radius);
      }
      EXPECT_LE(nearest, 0.5 * kSurfaceGap + 0.005) << "beam " << i << " trial " << trial;
    }
  }
  EXPECT_GT(returns, 20 * 300);
}

TEST(MoveScanTest, TheIdentityKeepsTheScan) {
  const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  const planning::Scan scan = ScanOf(spec, Pose2{}, World());
  const planning::Scan same = MoveScan(scan, Pose2{});
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    if (std::isfinite(scan.ranges[i])) {
      EXPECT_NEAR(same.ranges[i], scan.ranges[i], 1e-5) << i;
    } else {
      EXPECT_TRUE(std::isinf(same.ranges[i])) << i;
    }
  }
}

TEST(MoveScanTest, NearAndFarPointsAreClippedToTheSensorsLimits) {
  geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(2.5);
  spec.range_min = 0.1;
  planning::Scan scan{spec, std::vector<float>(static_cast<size_t>(spec.beams), 0.5f)};
  // Half a metre ahead is 0.05 m away after 0.45 m forward: read as range_min, an obstacle.
  const planning::Scan ahead = MoveScan(scan, Pose2{0.45, 0.0, 0.0});
  EXPECT_FLOAT_EQ(ahead.ranges[359], 0.1f);
  // Driving 2.2 m back puts the ring behind... the points ahead are 2.7 m off: no return.
  const planning::Scan back = MoveScan(scan, Pose2{-2.2, 0.0, 0.0});
  EXPECT_TRUE(std::isinf(back.ranges[359]));
}

TEST(MoveInputTest, GoalPathAndVelocityMoveToThePredictedFrame) {
  planning::PlanInput input;
  input.scan = {geometry::LidarSpec::Ust10lx(), std::vector<float>(720, 2.0f)};
  input.goal = {3.0, 1.0};
  input.global_path = {{1.0, 0.0}, {2.0, 0.5}};
  input.state = "s";
  input.max_speed = 0.7;
  const PredictedState at{Pose2{1.0, 0.0, M_PI / 2}, {0.3, 0.1}};
  const planning::PlanInput out = MoveInput(input, at);
  EXPECT_NEAR(out.goal.x, 1.0, 1e-12);  // (3, 1) seen from (1, 0) facing +y
  EXPECT_NEAR(out.goal.y, -2.0, 1e-12);
  ASSERT_EQ(out.global_path.size(), 2u);
  EXPECT_NEAR(out.global_path[0].x, 0.0, 1e-12);
  EXPECT_NEAR(out.global_path[1].x, 0.5, 1e-12);
  EXPECT_NEAR(out.global_path[1].y, -1.0, 1e-12);
  EXPECT_EQ(out.velocity.v, 0.3);
  EXPECT_EQ(out.state, "s");
  EXPECT_EQ(out.max_speed, 0.7);
}

TEST(MoveInputTest, HugeGoalsKeepTheirDirectionAndStayFinite) {
  planning::PlanInput input;
  input.scan = {geometry::LidarSpec::Ust10lx(), std::vector<float>(720, 2.0f)};
  const double huge = std::numeric_limits<double>::max();
  input.goal = {huge, huge};
  const PredictedState at{Pose2{0.5, 0.0, 0.0}, {}};
  const planning::PlanInput out = MoveInput(input, at);
  ASSERT_TRUE(std::isfinite(out.goal.x) && std::isfinite(out.goal.y));
  EXPECT_NEAR(std::atan2(out.goal.y, out.goal.x), M_PI / 4, 1e-6);
}

}  // namespace
}  // namespace mirage::remote
