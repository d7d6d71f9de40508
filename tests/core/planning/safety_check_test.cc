#include "core/planning/safety_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/planning/recovery.h"

namespace mirage::planning {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A 720-beam scan of a wall across the robot's path at x = wall_x (robot frame).
Scan WallAhead(double wall_x) {
  Scan s{geometry::LidarSpec::Ust10lx(30.0), std::vector<float>(720, kInf)};
  for (int i = 0; i < 720; ++i) {
    const double c = std::cos(s.layout.BeamAngle(i));
    if (c > 1e-3) s.ranges[i] = static_cast<float>(wall_x / c);
    if (s.ranges[i] > 30.0f) s.ranges[i] = kInf;
  }
  return s;
}

Scan Open() { return {geometry::LidarSpec::Ust10lx(30.0), std::vector<float>(720, kInf)}; }

TEST(OutlinePointsTest, CoversEverySideOnce) {
  const geometry::Footprint f{0.4, 0.2, 0.0, 0.0};
  const std::vector<geometry::Vec2> pts = OutlinePoints(f, 5);
  EXPECT_EQ(pts.size(), 16u);
  for (const geometry::Vec2& p : pts) {
    const bool on_x = std::abs(std::abs(p.x) - 0.2) < 1e-12 && std::abs(p.y) <= 0.1 + 1e-12;
    const bool on_y = std::abs(std::abs(p.y) - 0.1) < 1e-12 && std::abs(p.x) <= 0.2 + 1e-12;
    EXPECT_TRUE(on_x || on_y) << p.x << " " << p.y;
  }
}

TEST(SafetyCheckTest, FootprintBehindAReturnCollidesAndInFrontDoesNot) {
  const SafetyConfig config;
  const Scan scan = WallAhead(1.0);
  const SafetyCheck check(config, scan);
  const double front = config.footprint.HalfLength();
  EXPECT_FALSE(check.Collides({1.0 - front - 0.02, 0.0, 0.0}));
  EXPECT_TRUE(check.Collides({1.0 - front + 0.01, 0.0, 0.0}));
  EXPECT_TRUE(check.Collides({1.5, 0.0, 0.0})) << "beyond the wall is unseen space";
  EXPECT_FALSE(check.Collides({-0.3, 0.0, 0.0})) << "behind the robot is outside the view";
}

TEST(SafetyCheckTest, CollisionProbabilityFollowsTheObstacle) {
  SafetyConfig config;
  const Scan open = Open();
  EXPECT_EQ(SafetyCheck(config, open).CollisionProbability({1.0, 0.0}, 1), 0.0);
  const Scan wall = WallAhead(0.5);  // 0.5 s at 1 m/s reaches 0.5 m + half length
  EXPECT_EQ(SafetyCheck(config, wall).CollisionProbability({1.0, 0.0}, 1), 1.0);
  EXPECT_EQ(SafetyCheck(config, wall).CollisionProbability({0.0, 0.0}, 1), 0.0);
}

TEST(SafetyCheckTest, MakeSafeSlowsDownUntilTheCheckPasses) {
  const SafetyConfig config;
  const Scan wall = WallAhead(0.7);
  const SafetyCheck check(config, wall);
  robot::Twist cmd{1.2, 0.0};
  double p = 1.0;
  ASSERT_TRUE(check.MakeSafe(&cmd, &p, 3));
  EXPECT_LT(cmd.v, 1.2);
  EXPECT_GT(cmd.v, 0.2);
  EXPECT_LE(p, config.max_collision_probability);
  // Property: the nominal rollout of the safe command does not touch the wall.
  geometry::Pose2 pose;
  for (int k = 0; k < config.steps; ++k) {
    pose = robot::Integrate(pose, cmd, config.step_s);
    EXPECT_FALSE(check.Collides(pose)) << k;
  }
}

// The recovery tests' setting: short recovery phases, a noise-free 1 s look-ahead, and a wall
// 0.36 m ahead (WallAhead(0.36)): the footprint's corners turn on a 0.338 m circle, so turning
// is safe, but even a crawl at min_speed for the look-ahead reaches it.
RecoveryConfig ShortRecovery() {
  RecoveryConfig rc;
  rc.turn_cycles = 3;
  rc.backup_cycles = 2;
  return rc;
}

SafetyConfig NoiseFreeCheck() {
  SafetyConfig sc;
  sc.steps = 10;
  sc.step_s = 0.1;
  sc.v_noise = 0.0;
  sc.w_noise = 0.0;
  sc.min_speed = 0.15;
  return sc;
}

TEST(GuardTest, RecoveryTurnsThenBacksUpThenTriesAgain) {
  const RecoveryConfig rc = ShortRecovery();
  const Scan wall = WallAhead(0.36);
  const SafetyCheck check(NoiseFreeCheck(), wall);
  PlannerState st;
  std::vector<Mode> modes;
  std::vector<robot::Twist> cmds;
  for (int i = 0; i < 7; ++i) {
    ++st.cycle;
    const GuardedCommand g = Guard(check, rc, {0.8, 0.0}, {0.0, -1.0}, &st);
    modes.push_back(g.mode);
    cmds.push_back(g.cmd);
  }
  for (Mode m : modes) EXPECT_EQ(m, Mode::kRecovery);
  // Turn towards the goal (clockwise) for 3 cycles, back up for 2, then turn again.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cmds[i].v, 0.0) << i;
    EXPECT_LT(cmds[i].w, 0.0) << i;
  }
  for (int i = 3; i < 5; ++i) {
    EXPECT_EQ(cmds[i].v, rc.backup_speed) << i;
    EXPECT_EQ(cmds[i].w, 0.0) << i;
  }
  EXPECT_EQ(cmds[5].v, 0.0);
  EXPECT_LT(cmds[5].w, 0.0);
}

// The state bytes come from the client: a forged cycles_left (int16 max) runs the phase no
// longer than the configuration gives it (issue 14's audit: it backed up for half an hour).
TEST(GuardTest, AForgedPhaseLengthIsCappedByTheConfiguration) {
  const RecoveryConfig rc = ShortRecovery();
  const Scan wall = WallAhead(0.36);  // turning is safe, going ahead is not, backing up is
  const SafetyCheck check(NoiseFreeCheck(), wall);
  PlannerState st;
  st.recovery = PlannerState::Recovery::kBackUp;
  st.cycles_left = 32767;
  int backing = 0;
  for (int i = 0; i < 20 && st.recovery == PlannerState::Recovery::kBackUp; ++i) {
    ++st.cycle;
    const GuardedCommand g = Guard(check, rc, {0.8, 0.0}, {0.0, -1.0}, &st);
    if (g.cmd.v == rc.backup_speed) ++backing;
    EXPECT_LE(st.cycles_left, rc.backup_cycles);
  }
  EXPECT_EQ(backing, rc.backup_cycles);
  st.recovery = PlannerState::Recovery::kTurn;
  st.cycles_left = 32767;
  ++st.cycle;
  Guard(check, rc, {0.8, 0.0}, {0.0, -1.0}, &st);
  EXPECT_LE(st.cycles_left, rc.turn_cycles);
}

TEST(GuardTest, ASafePolicyPassesAndEndsATurn) {
  const Scan open = Open();
  const SafetyCheck check(SafetyConfig{}, open);
  PlannerState st;
  st.recovery = PlannerState::Recovery::kTurn;
  st.cycles_left = 10;
  const GuardedCommand g = Guard(check, RecoveryConfig{}, {0.7, 0.2}, {1.0, 0.0}, &st);
  EXPECT_EQ(g.mode, Mode::kFollow);
  EXPECT_EQ(g.cmd.v, 0.7);
  EXPECT_EQ(g.cmd.w, 0.2);
  EXPECT_EQ(st.recovery, PlannerState::Recovery::kNone);
}

}  // namespace
}  // namespace mirage::planning
