#include "core/planning/dwa_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/common/rng.h"
#include "core/geometry/ray_cast.h"
#include "core/sim/barn_metric.h"
#include "core/sim/lidar_simulator.h"
#include "tests/core/planning/dwa_test_inputs.h"

namespace mirage::planning {
namespace {

using geometry::Circle;
using geometry::Pose2;
using geometry::Vec2;
using testing::Lidar;
using testing::StraightPath;

constexpr float kNoReturn = std::numeric_limits<float>::infinity();

// A noiseless scan of 'obstacles' (robot frame) from the robot at the origin.
Scan ScanOf(const std::vector<Circle>& obstacles, const geometry::LidarSpec& spec = Lidar()) {
  Scan scan;
  scan.layout = spec;
  const sim::LidarSimulator lidar(spec, 0.0);
  common::Rng rng(1);
  lidar.Scan(Pose2{}, obstacles, rng, &scan.ranges);
  return scan;
}

Scan EmptyScan() {
  Scan scan;
  scan.layout = Lidar();
  scan.ranges.assign(scan.layout.beams, kNoReturn);
  return scan;
}

// The returns of a scan in the robot frame, computed independently of the planner.
std::vector<Vec2> ScanPoints(const Scan& scan) {
  std::vector<Vec2> points;
  for (int i = 0; i < scan.layout.beams; ++i) {
    const double r = scan.ranges[i];
    if (!(r >= scan.layout.range_min && r <= scan.layout.range_max)) continue;
    const double a = scan.layout.BeamAngle(i);
    points.push_back(scan.layout.mount.Transform({r * std::cos(a), r * std::sin(a)}));
  }
  return points;
}

bool TouchesAny(const geometry::Footprint& footprint, const Pose2& pose,
                const std::vector<Vec2>& points) {
  const geometry::OrientedBox box = footprint.At(pose);
  for (const Vec2& p : points) {
    if (box.Distance(p) <= 0.0) return true;
  }
  return false;
}

// Cylinders of BARN's radius along a straight wall from 'a' to 'b', 'spacing' apart.
std::vector<Circle> Wall(Vec2 a, Vec2 b, double spacing = 0.1) {
  std::vector<Circle> wall;
  const double length = (b - a).Norm();
  const int n = static_cast<int>(std::ceil(length / spacing));
  for (int i = 0; i <= n; ++i) wall.push_back({a + (b - a) * (static_cast<double>(i) / n), 0.075});
  return wall;
}

PlanInput Input(const Scan& scan, Vec2 goal, robot::Twist velocity = {}) {
  PlanInput input;
  input.scan = scan;
  input.goal = goal;
  input.velocity = velocity;
  return input;
}

TEST(DwaConfigTest, DefaultsAreValidAndBadValuesAreRefused) {
  EXPECT_TRUE(DwaConfig{}.Validate().ok());
  auto refused = [](auto mutate) {
    DwaConfig c;
    mutate(c);
    return c.Validate().code() == absl::StatusCode::kInvalidArgument;
  };
  EXPECT_TRUE(refused([](DwaConfig& c) { c.max_speed = 0.0; }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.max_speed = 3.0; }));   // above limits.v_max
  EXPECT_TRUE(refused([](DwaConfig& c) { c.min_speed = -1.0; }));  // below limits.v_min
  EXPECT_TRUE(refused([](DwaConfig& c) { c.v_samples = 0; }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.sim_step = 5.0; }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.sim_time = std::nan(""); }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.clearance_weight = -1.0; }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.clearance_cap = 0.0; }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.grid_resolution = 0.0; }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.footprint.padding = -0.1; }));
  EXPECT_TRUE(refused([](DwaConfig& c) { c.recovery_w = 10.0; }));
}

TEST(DwaPlannerTest, InfoNamesTheBaseline) {
  const DwaPlanner planner(DwaConfig{}, Lidar());
  EXPECT_EQ(planner.info().name, "dwa");
  EXPECT_EQ(planner.info().kind, "dwa");
  EXPECT_EQ(planner.info().lidar.beams, 720);
}

TEST(DwaPlannerTest, BadInputIsInvalidArgument) {
  const DwaPlanner planner(DwaConfig{}, Lidar());
  PlanInput input = Input(EmptyScan(), {5.0, 0.0});
  input.scan.ranges[3] = std::nanf("");
  EXPECT_EQ(planner.Plan(input).status().code(), absl::StatusCode::kInvalidArgument);
  input = Input(EmptyScan(), {5.0, 0.0});
  input.scan.ranges.pop_back();
  EXPECT_EQ(planner.Plan(input).status().code(), absl::StatusCode::kInvalidArgument);
  input = Input(EmptyScan(), {std::numeric_limits<double>::infinity(), 0.0});
  EXPECT_EQ(planner.Plan(input).status().code(), absl::StatusCode::kInvalidArgument);
  input = Input(EmptyScan(), {5.0, 0.0});
  input.max_speed = -1.0;
  EXPECT_EQ(planner.Plan(input).status().code(), absl::StatusCode::kInvalidArgument);
  input = Input(EmptyScan(), {5.0, 0.0});
  input.state = "not ours";
  EXPECT_EQ(planner.Plan(input).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(DwaPlannerTest, GoalWithinToleranceIsReached) {
  const DwaPlanner planner(DwaConfig{}, Lidar());
  absl::StatusOr<PlanOutput> out = planner.Plan(Input(EmptyScan(), {0.2, 0.1}, {1.0, 0.5}));
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kGoalReached);
  EXPECT_EQ(out->cmd.v, 0.0);
  EXPECT_EQ(out->cmd.w, 0.0);
  EXPECT_TRUE(out->state.empty());
}

TEST(DwaPlannerTest, DrivesTowardTheGoalAtTopSpeedInFreeSpace) {
  const DwaConfig config;
  const DwaPlanner planner(config, Lidar());
  for (bool with_path : {false, true}) {
    SCOPED_TRACE(with_path ? "with path" : "goal only");
    // Cruising straight at the goal: keep top speed and heading.
    PlanInput input = Input(EmptyScan(), {10.0, 0.0}, {config.max_speed, 0.0});
    if (with_path) input.global_path = StraightPath(input.goal);
    absl::StatusOr<PlanOutput> out = planner.Plan(input);
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_EQ(out->mode, Mode::kFollow);
    EXPECT_DOUBLE_EQ(out->cmd.v, config.max_speed);
    EXPECT_NEAR(out->cmd.w, 0.0, 0.05);
    EXPECT_NEAR(out->diagnostics.local_goal.x, 1.0, 1e-9);
    EXPECT_GT(out->diagnostics.compute_us, 0.0);

    // From rest with the goal to the left: speed up (within one period's acceleration) and turn
    // left.
    input = Input(EmptyScan(), {3.0, 3.0});
    if (with_path) input.global_path = StraightPath(input.goal);
    out = planner.Plan(input);
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_EQ(out->mode, Mode::kFollow);
    const double dv = config.limits.linear_accel * config.control_period;
    const double dw = config.limits.angular_accel * config.control_period;
    EXPECT_GT(out->cmd.v, 0.0);
    EXPECT_LE(out->cmd.v, dv + 1e-12);
    EXPECT_GT(out->cmd.w, 0.5 * dw);
    EXPECT_LE(out->cmd.w, dw + 1e-12);
    EXPECT_NEAR(out->diagnostics.local_goal.x, std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(out->diagnostics.local_goal.y, std::sqrt(0.5), 1e-9);
  }
}

TEST(DwaPlannerTest, RequestedMaxSpeedIsRespected) {
  const DwaPlanner planner(DwaConfig{}, Lidar());
  for (double v0 : {0.0, 0.45, 0.5, 1.5}) {
    PlanInput input = Input(EmptyScan(), {10.0, 0.0}, {v0, 0.0});
    input.max_speed = 0.5;
    absl::StatusOr<PlanOutput> out = planner.Plan(input);
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_LE(std::abs(out->cmd.v), 0.5) << "v0 " << v0;
    if (v0 >= 0.45) {
      EXPECT_DOUBLE_EQ(out->cmd.v, 0.5) << "v0 " << v0;
    }
  }
}

TEST(DwaPlannerTest, MountOffsetMovesTheReturns) {
  // A wall 2.5 m ahead of the sensor: clear of every rollout at 0.5 m/s, but with the sensor
  // 1.9 m behind the base it is 0.6 m ahead of the base, and all of them reach it.
  const DwaConfig config;
  const DwaPlanner planner(config, Lidar());
  Scan scan = ScanOf(Wall({2.5, -3.0}, {2.5, 3.0}));
  PlanInput input = Input(scan, {5.0, 0.0}, {0.5, 0.0});
  absl::StatusOr<PlanOutput> out = planner.Plan(input);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kFollow);
  input.scan.layout.mount = {-1.9, 0.0, 0.0};
  out = planner.Plan(input);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kRecovery);
}

TEST(DwaPlannerTest, BlockedWhileMovingBrakesAlongItsArc) {
  // A wall 0.9 m ahead at 1 m/s, turning gently: every rollout in the window reaches it.
  const DwaConfig config;
  const DwaPlanner planner(config, Lidar());
  const Scan scan = ScanOf(Wall({0.9, -3.0}, {0.9, 3.0}));
  absl::StatusOr<PlanOutput> out = planner.Plan(Input(scan, {5.0, -1.0}, {1.0, 0.2}));
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kRecovery);
  const double dv = config.limits.linear_accel * config.control_period;
  EXPECT_NEAR(out->cmd.v, 1.0 - dv, 1e-12);
  EXPECT_NEAR(out->cmd.w / out->cmd.v, 0.2, 1e-12);  // same curvature
  EXPECT_FALSE(out->diagnostics.reason.empty());
}

TEST(DwaPlannerTest, BlockedAtRestTurnsTowardTheGoal) {
  // At rest 17 cm short of a wall, goal to the right: it can creep at most a few centimetres
  // in the rollout time, but it can turn; it turns right.
  const DwaPlanner planner(DwaConfig{}, Lidar());
  const Scan scan = ScanOf(Wall({0.5, -3.0}, {0.5, 3.0}, 0.05));
  for (bool with_path : {false, true}) {
    PlanInput input = Input(scan, {0.0, -5.0});
    if (with_path) input.global_path = {{0.0, 0.0}, {0.0, -5.0}};
    absl::StatusOr<PlanOutput> out = planner.Plan(input);
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_EQ(out->mode, Mode::kFollow) << with_path;
    EXPECT_LT(out->cmd.v, 0.06) << with_path;
    EXPECT_LT(out->cmd.w, -0.1) << with_path;
  }
}

TEST(DwaPlannerTest, RecoveryTurnsOnlyWhereTheTurnIsClear) {
  // Stopped but still spinning left (so every window sample turns left), with a cylinder 4 cm
  // beside the front of the left side: a left turn sweeps into it, a short right turn does not.
  const DwaConfig config;
  const DwaPlanner planner(config, Lidar());
  const Scan scan = ScanOf({{{0.15, 0.33}, 0.075}});
  absl::StatusOr<PlanOutput> out = planner.Plan(Input(scan, {5.0, -1.6}, {0.0, 1.0}));
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kRecovery);
  EXPECT_EQ(out->cmd.v, 0.0);
  EXPECT_DOUBLE_EQ(out->cmd.w, -config.recovery_w);  // towards the goal on the right
  out = planner.Plan(Input(scan, {5.0, 1.6}, {0.0, 1.0}));
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kRecovery);
  EXPECT_EQ(out->cmd.v, 0.0);
  EXPECT_EQ(out->cmd.w, 0.0);  // the goal is on the left, where the turn is blocked
}

TEST(DwaPlannerTest, FollowsTheGlobalPathRatherThanTheGoalDirection) {
  // The goal is straight ahead, but the path to it swings out to the left first.
  const DwaPlanner planner(DwaConfig{}, Lidar());
  PlanInput input = Input(EmptyScan(), {8.0, 0.0}, {1.0, 0.0});
  for (double x = 0.0; x <= 8.0; x += 0.1)
    input.global_path.push_back({x, 3.0 * std::sin(M_PI * x / 8.0)});
  absl::StatusOr<PlanOutput> out = planner.Plan(input);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kFollow);
  EXPECT_GT(out->cmd.w, 0.2);
  EXPECT_GT(out->diagnostics.local_goal.y, 0.3);
  input.global_path.clear();
  out = planner.Plan(input);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_NEAR(out->cmd.w, 0.0, 0.05);
}

TEST(DwaPlannerTest, BlockedWithNoRoomToTurnStops) {
  // A dead end as wide as the footprint plus 4 cm: it cannot turn (its corners reach 0.33 m)
  // and every forward rollout hits the end wall 1 cm ahead; standing still is all that is left
  // (DWA's (0, 0) sample, or recovery's stop).
  const DwaPlanner planner(DwaConfig{}, Lidar());
  std::vector<Circle> walls = Wall({-1.0, 0.31}, {0.6, 0.31}, 0.05);
  for (const Circle& c : Wall({-1.0, -0.31}, {0.6, -0.31}, 0.05)) walls.push_back(c);
  for (const Circle& c : Wall({0.34, -0.31}, {0.34, 0.31}, 0.05)) walls.push_back(c);
  const Scan scan = ScanOf(walls);
  absl::StatusOr<PlanOutput> out = planner.Plan(Input(scan, {5.0, 0.0}, {0.0, 0.0}));
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->cmd.v, 0.0);
  EXPECT_EQ(out->cmd.w, 0.0);
  // With a goal behind, the window's pure rotations are blocked too (w = 0 is not sampled
  // when the robot is turning): recovery, and it stops.
  out = planner.Plan(Input(scan, {-5.0, 0.0}, {0.0, 0.4}));
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kRecovery);
  EXPECT_EQ(out->cmd.v, 0.0);
  EXPECT_EQ(out->cmd.w, 0.0);
}

TEST(DwaPlannerTest, StopsShortOfAWallInsteadOfTouchingIt) {
  // Creeping at a wall just beyond the footprint: whatever it picks never touches it.
  const DwaConfig config;
  const DwaPlanner planner(config, Lidar());
  const Scan scan = ScanOf(Wall({0.45, -3.0}, {0.45, 3.0}, 0.05));
  const std::vector<Vec2> points = ScanPoints(scan);
  absl::StatusOr<PlanOutput> out = planner.Plan(Input(scan, {5.0, 0.0}, {0.05, 0.0}));
  ASSERT_TRUE(out.ok()) << out.status();
  for (int k = 1; k <= 15; ++k) {
    EXPECT_FALSE(TouchesAny(config.footprint, robot::Integrate(Pose2{}, out->cmd, 0.1 * k), points))
        << "step " << k << " cmd " << out->cmd.v << ", " << out->cmd.w;
  }
}

// Random scenes. The returned command's rollout (exact arcs, 10 ms poses) never touches the
// scan with the planning footprint, nor, in its first second (longer than any stop), a
// cylinder in full view with the collision box (later, a rollout curling round a cylinder can
// reach its unseen back); and the planner finds a command whenever a brute-force check finds
// a window sample clear by 3.5 cm (the planner grows the footprint by up to that much for the
// sweep between its poses).
TEST(DwaPlannerTest, NeverPicksACollidingCommandInRandomScenes) {
  const DwaConfig config;
  const DwaPlanner planner(config, Lidar());
  const sim::RobotOutline collision_box = sim::JackalOutline(sim::OutlineKind::kJackal);
  geometry::Footprint inner = config.footprint, outer = config.footprint;
  inner.length -= 0.002;  // rounding
  inner.width -= 0.002;
  outer.padding += 0.035;  // beyond the planner's sweep allowance for the hardest turns here
  const int steps = static_cast<int>(std::lround(config.sim_time / 0.01));
  auto rollout_free = [&](robot::Twist t, const geometry::Footprint& f,
                          const std::vector<Vec2>& points) {
    for (int k = 1; k <= steps; ++k) {
      if (TouchesAny(f, robot::Integrate(Pose2{}, t, 0.01 * k), points)) return false;
    }
    return true;
  };
  common::Rng rng(20240611);
  int follow = 0, recovery = 0;
  for (int scene = 0; scene < 300; ++scene) {
    SCOPED_TRACE(absl::StrFormat("scene %d", scene));
    std::vector<Circle> obstacles;
    const int count = static_cast<int>(rng.UniformInt(1, 80));
    geometry::Footprint keep_out = config.footprint;
    keep_out.padding += 0.04;
    while (static_cast<int>(obstacles.size()) < count) {
      const Circle c{{rng.Uniform(-1.5, 4.0), rng.Uniform(-3.0, 3.0)},
                     rng.Bernoulli(0.8) ? 0.075 : rng.Uniform(0.02, 0.4)};
      if (keep_out.At(Pose2{}).Distance(c.centre) <= c.radius) continue;
      obstacles.push_back(c);
    }
    if (rng.Bernoulli(0.2)) {  // a wall across, sometimes with a gap
      const double x = rng.Uniform(0.5, 3.0);
      for (const Circle& c : Wall({x, -3.0}, {x, 3.0}, 0.1)) {
        if (std::abs(c.centre.y) > 0.35 || rng.Bernoulli(0.5)) obstacles.push_back(c);
      }
    }
    const Scan scan = ScanOf(obstacles);
    const std::vector<Vec2> points = ScanPoints(scan);
    // The planner cannot know what the scan does not see: the collision box is checked against
    // the cylinders no other one hides (every beam that would hit one returns from it).
    std::vector<Circle> visible;
    for (const Circle& c : obstacles) {
      bool seen = true;
      for (int i = 0; i < scan.layout.beams && seen; ++i) {
        const double a = scan.layout.BeamAngle(i);
        const double t = geometry::RayCast({{0.0, 0.0}, {std::cos(a), std::sin(a)}}, c);
        seen = !(t <= scan.layout.range_max) || std::abs(scan.ranges[i] - t) < 1e-4;
      }
      if (seen) visible.push_back(c);
    }
    const robot::Twist velocity{rng.Uniform(0.0, 2.0), rng.Uniform(-1.5, 1.5)};
    const double goal_angle = rng.Uniform(-M_PI, M_PI);
    const double goal_distance = rng.Uniform(1.0, 8.0);
    PlanInput input =
        Input(scan, {goal_distance * std::cos(goal_angle), goal_distance * std::sin(goal_angle)},
              velocity);
    if (rng.Bernoulli(0.5)) input.global_path = StraightPath(input.goal);
    absl::StatusOr<PlanOutput> out = planner.Plan(input);
    ASSERT_TRUE(out.ok()) << out.status();

    const robot::Limits& lim = config.limits;
    const double dv = lim.linear_accel * config.control_period;
    const double dw = lim.angular_accel * config.control_period;
    const double v_lo = std::clamp(velocity.v - dv, config.min_speed, config.max_speed);
    const double v_hi = std::clamp(velocity.v + dv, config.min_speed, config.max_speed);
    const double w_lo = std::clamp(velocity.w - dw, -lim.w_max, lim.w_max);
    const double w_hi = std::clamp(velocity.w + dw, -lim.w_max, lim.w_max);
    if (out->mode == Mode::kFollow) {
      ++follow;
      EXPECT_GE(out->cmd.v, v_lo - 1e-9);
      EXPECT_LE(out->cmd.v, v_hi + 1e-9);
      EXPECT_GE(out->cmd.w, w_lo - 1e-9);
      EXPECT_LE(out->cmd.w, w_hi + 1e-9);
      EXPECT_TRUE(rollout_free(out->cmd, inner, points)) << out->cmd.v << ", " << out->cmd.w;
      // Until it could have stopped, it hits nothing, not even a cylinder it cannot see.
      const double t_stop =
          config.control_period + std::max(out->cmd.v / (2.0 * lim.linear_accel),
                                           std::abs(out->cmd.w) / (2.0 * lim.angular_accel));
      for (int k = 1; 0.01 * k <= t_stop; ++k) {
        const Pose2 pose = robot::Integrate(Pose2{}, out->cmd, 0.01 * k);
        ASSERT_FALSE(sim::Collides(collision_box, pose, obstacles))
            << "t " << 0.01 * k << " cmd " << out->cmd.v << ", " << out->cmd.w;
      }
      for (int k = 1; k <= 100; ++k) {
        const Pose2 pose = robot::Integrate(Pose2{}, out->cmd, 0.01 * k);
        ASSERT_FALSE(sim::Collides(collision_box, pose, visible))
            << "t " << 0.01 * k << " cmd " << out->cmd.v << ", " << out->cmd.w;
      }
      continue;
    }
    ++recovery;
    EXPECT_EQ(out->mode, Mode::kRecovery);
    if (velocity.v > dv) {  // braking along its arc
      EXPECT_NEAR(out->cmd.v, velocity.v - dv, 1e-12);
      EXPECT_NEAR(out->cmd.w * velocity.v, velocity.w * out->cmd.v, 1e-12);
    } else {
      EXPECT_EQ(out->cmd.v, 0.0);
    }
    for (int i = 0; i < config.v_samples; ++i) {
      for (int j = 0; j < config.w_samples; ++j) {
        const robot::Twist t{v_lo + (v_hi - v_lo) * i / (config.v_samples - 1),
                             w_lo + (w_hi - w_lo) * j / (config.w_samples - 1)};
        EXPECT_FALSE(rollout_free(t, outer, points)) << "missed " << t.v << ", " << t.w;
      }
    }
  }
  // Both branches were exercised.
  EXPECT_GT(follow, 100);
  EXPECT_GT(recovery, 10);
}

TEST(DwaPlannerTest, DoesNotPlanItsStopIntoTheShadowOfAnObstacle) {
  // Circling left at nearly 2 m/s; a cylinder ahead-left hides another one just behind it. The
  // tightest left turn is clear of every return, but its stopping path runs into the shadow
  // and onto the hidden cylinder; braking along the current arc clears it by 2 cm with the
  // whole Jackal (chassis and wheels).
  const DwaConfig config;
  const DwaPlanner planner(config, Lidar());
  const std::vector<Circle> obstacles = {{{0.402, 0.517}, 0.075}, {{0.7406, 0.9097}, 0.075}};
  const Scan scan = ScanOf(obstacles);
  for (const Vec2& p : ScanPoints(scan)) {
    ASSERT_GT((p - obstacles[1].centre).Norm(), 0.076);  // hidden indeed
  }
  absl::StatusOr<PlanOutput> out = planner.Plan(Input(scan, {1.059, 2.807}, {1.927, 2.266}));
  ASSERT_TRUE(out.ok()) << out.status();
  // The command for one control period, then braking along its arc (v and w falling together,
  // within both limits): the path the robot takes when it stops, which must clear the hidden
  // cylinder with the whole Jackal's outline.
  const robot::Limits& lim = config.limits;
  const double dt = 0.001;
  const double t_brake =
      std::max(out->cmd.v / lim.linear_accel, std::abs(out->cmd.w) / lim.angular_accel);
  Pose2 pose;
  for (int k = 1; k * dt <= config.control_period + t_brake; ++k) {
    const double t = k * dt - config.control_period;
    const double scale = t <= 0.0 ? 1.0 : std::max(0.0, 1.0 - t / t_brake);
    pose = robot::Integrate(pose, {out->cmd.v * scale, out->cmd.w * scale}, dt);
    ASSERT_FALSE(sim::Collides(sim::JackalOutline(sim::OutlineKind::kJackal), pose, obstacles))
        << "t " << k * dt << " cmd " << out->cmd.v << ", " << out->cmd.w;
  }
}

TEST(DwaPlannerTest, ThreadsMayShareOnePlanner) {
  const DwaPlanner planner(DwaConfig{}, Lidar());
  const Scan scan = ScanOf(Wall({1.5, -1.0}, {1.5, 1.0}));
  const PlanInput input = Input(scan, {5.0, 0.5}, {0.8, 0.0});
  const PlanOutput expected = *planner.Plan(input);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) {
        const PlanOutput out = *planner.Plan(input);
        if (out.cmd.v != expected.cmd.v || out.cmd.w != expected.cmd.w) ++mismatches[t];
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

}  // namespace
}  // namespace mirage::planning
