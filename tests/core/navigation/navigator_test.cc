#include "core/navigation/navigator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/sim/barn_metric.h"
#include "core/sim/barn_world.h"
#include "core/sim/lidar_simulator.h"
#include "tests/support/barn_dir.h"

// Counts heap allocations while g_count_allocations is set (the per-cycle allocation check).
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that these pair with the operator new above.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace mirage::navigation {
namespace {

using geometry::Circle;
using geometry::LidarSpec;
using geometry::Pose2;
using geometry::Vec2;
using ::testing::HasSubstr;

constexpr double kDt = 0.05;  // 20 Hz

absl::StatusOr<sim::BarnWorld> LoadWorld(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "/worlds/world_%03d.txt", index);
  return sim::LoadBarnWorld(testing::BarnDir() + name,
                            testing::BarnDir() + "/containment_walls.txt");
}

double Clearance(Vec2 p, const std::vector<Circle>& circles) {
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : circles) best = std::min(best, (p - c.centre).Norm() - c.radius);
  return best;
}

// Moves 'distance' metres along 'path' from its first point; the heading follows the path.
Pose2 AdvanceAlong(const std::vector<Vec2>& path, double distance, const Pose2& pose) {
  if (path.size() < 2) return pose;
  double left = distance;
  for (size_t i = 1; i < path.size(); ++i) {
    const Vec2 d = path[i] - path[i - 1];
    const double len = d.Norm();
    if (len <= 0.0) continue;
    const double yaw = std::atan2(d.y, d.x);
    if (left <= len || i + 1 == path.size()) {
      const Vec2 p = path[i - 1] + d * (std::min(left, len) / len);
      return {p.x, p.y, yaw};
    }
    left -= len;
  }
  return pose;
}

struct Drive {
  bool reached = false;
  int cycles = 0;
  int cycles_without_path = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  Vec2 tightest;
  bool box_contact = false;
  int plans = 0;
  double update_us = 0.0;  // mean wall time of Navigator::Update
};

// The robot follows the navigator's path at 'speed' (a kinematic stand-in for a local planner)
// through a BARN world, scanning with the simulated UST-10LX every cycle.
Drive DriveThrough(const sim::BarnWorld& world, Navigator* navigator, double speed, int max_cycles,
                   uint64_t seed) {
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const sim::LidarSimulator lidar(spec, 0.001);
  const sim::RobotOutline box = sim::JackalOutline(sim::OutlineKind::kJackal);
  common::Rng rng(seed);
  std::vector<float> ranges;
  Pose2 pose = world.start;
  navigator->SetGoal(world.goal);
  Drive drive;
  double update_s = 0.0;
  for (int k = 0; k < max_cycles; ++k) {
    lidar.Scan(pose, world.obstacles, rng, &ranges);
    const auto t0 = std::chrono::steady_clock::now();
    const NavigationStatus& status = navigator->Update(k * kDt, pose, spec, ranges.data());
    update_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    drive.cycles = k + 1;
    if (status.goal_reached) {
      drive.reached = true;
      break;
    }
    if (!status.has_path) {
      ++drive.cycles_without_path;
      continue;
    }
    pose = AdvanceAlong(navigator->path(), speed * kDt, pose);
    const double c = Clearance(pose.Position(), world.obstacles);
    if (c < drive.min_clearance) {
      drive.min_clearance = c;
      drive.tightest = pose.Position();
    }
    drive.box_contact = drive.box_contact || sim::Collides(box, pose, world.obstacles);
  }
  drive.plans = navigator->plans();
  drive.update_us = 1e6 * update_s / drive.cycles;
  return drive;
}

// Scans of a world of discs from 'pose', in the Navigator's layout.
std::vector<float> ScanOf(const std::vector<Circle>& world, const Pose2& pose,
                          const LidarSpec& spec) {
  const sim::LidarSimulator lidar(spec, 0.0);
  common::Rng rng(1);
  std::vector<float> ranges;
  lidar.Scan(pose, world, rng, &ranges);
  return ranges;
}

TEST(NavigatorConfigTest, DefaultsAreValid) { EXPECT_TRUE(NavigatorConfig{}.Validate().ok()); }

TEST(NavigatorConfigTest, EachBadFieldIsNamedWithItsPart) {
  struct Case {
    const char* field;
    void (*spoil)(NavigatorConfig&);
  };
  const Case cases[] = {
      {"grid: GridConfig.resolution", [](NavigatorConfig& c) { c.grid.resolution = -1.0; }},
      {"grid: GridConfig.max_trace_range",
       [](NavigatorConfig& c) { c.grid.max_trace_range = 0.0; }},
      {"planner: GridPlannerConfig.robot_radius",
       [](NavigatorConfig& c) { c.planner.robot_radius = 0.0; }},
      {"planner: GridPlannerConfig.inflation_radius",
       [](NavigatorConfig& c) { c.planner.inflation_radius = 0.1; }},
      {"progress: ProgressConfig.window_s", [](NavigatorConfig& c) { c.progress.window_s = 0.0; }},
      {"replan_period_s", [](NavigatorConfig& c) { c.replan_period_s = 0.0; }},
      {"blocked_lookahead_m", [](NavigatorConfig& c) { c.blocked_lookahead_m = -1.0; }},
      {"goal_tolerance", [](NavigatorConfig& c) { c.goal_tolerance = std::nan(""); }},
  };
  for (const Case& c : cases) {
    NavigatorConfig config;
    c.spoil(config);
    const absl::Status status = config.Validate();
    EXPECT_TRUE(absl::IsInvalidArgument(status)) << c.field;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.field));
  }
}

TEST(NavigatorTest, NoGoalNoPath) {
  Navigator navigator{NavigatorConfig{}};
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const std::vector<float> ranges(spec.beams, std::numeric_limits<float>::infinity());
  const NavigationStatus& status = navigator.Update(0.0, Pose2{}, spec, ranges.data());
  EXPECT_FALSE(status.has_path);
  EXPECT_TRUE(status.path.empty());
  EXPECT_FALSE(status.goal_reached);
  EXPECT_FALSE(status.stuck);
  EXPECT_EQ(navigator.plans(), 0);
  EXPECT_TRUE(navigator.grid().Known(200, 200));  // the map is still built
}

TEST(NavigatorTest, ReportsPathAndGoalInTheRobotFrame) {
  Navigator navigator{NavigatorConfig{}};
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const std::vector<Circle> world = {{{2.0, 1.0}, 0.075}, {{2.5, 1.9}, 0.075}};
  const Pose2 pose{1.0, 1.0, 0.7};
  const Vec2 goal{4.0, 3.0};
  navigator.SetGoal(goal);
  const std::vector<float> ranges = ScanOf(world, pose, spec);
  const NavigationStatus& status = navigator.Update(0.0, pose, spec, ranges.data());
  ASSERT_TRUE(status.has_path);
  ASSERT_EQ(status.path.size(), navigator.path().size());
  for (size_t i = 0; i < status.path.size(); ++i) {
    const Vec2 expected = pose.InverseTransform(navigator.path()[i]);
    EXPECT_NEAR(status.path[i].x, expected.x, 1e-9);
    EXPECT_NEAR(status.path[i].y, expected.y, 1e-9);
  }
  EXPECT_NEAR(status.path.front().x, 0.0, 1e-9);  // starts at the robot
  EXPECT_NEAR(status.path.front().y, 0.0, 1e-9);
  const Vec2 g = pose.InverseTransform(goal);
  EXPECT_NEAR(status.goal.x, g.x, 1e-9);
  EXPECT_NEAR(status.goal.y, g.y, 1e-9);
  EXPECT_NEAR(status.path.back().x, g.x, 1e-9);
  EXPECT_NEAR(status.path.back().y, g.y, 1e-9);
  EXPECT_FALSE(status.goal_reached);
}

TEST(NavigatorTest, PathStartsAtThePointNearestTheRobotAsItMoves) {
  NavigatorConfig config;
  config.replan_period_s = 1000.0;  // no periodic replans: the path is trimmed, not replanned
  Navigator navigator(config);
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const std::vector<float> open(spec.beams, std::numeric_limits<float>::infinity());
  navigator.SetGoal({5.0, 0.0});
  navigator.Update(0.0, Pose2{}, spec, open.data());
  ASSERT_EQ(navigator.plans(), 1);
  const std::vector<Vec2> planned = navigator.path();
  for (int k = 1; k <= 20; ++k) {
    const Pose2 pose{0.1 * k, 0.03, 0.0};  // beside the path, moving along it
    const NavigationStatus& status = navigator.Update(0.05 * k, pose, spec, open.data());
    ASSERT_TRUE(status.has_path);
    double best = std::numeric_limits<double>::infinity();
    for (const Vec2& p : planned) best = std::min(best, (p - pose.Position()).Norm());
    EXPECT_NEAR((navigator.path().front() - pose.Position()).Norm(), best, 1e-9) << k;
    EXPECT_NEAR(navigator.path().back().x, 5.0, 1e-9);
  }
  EXPECT_EQ(navigator.plans(), 1);
}

TEST(NavigatorTest, GoalOutsideTheWindowIsPlannedTowards) {
  Navigator navigator{NavigatorConfig{}};  // 20 m window
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const std::vector<Circle> world = {
      {{1.5, 0.0}, 0.075}, {{1.5, 0.15}, 0.075}, {{1.5, -0.15}, 0.075}};
  const Vec2 goal{40.0, 5.0};
  navigator.SetGoal(goal);
  const std::vector<float> ranges = ScanOf(world, Pose2{}, spec);
  const NavigationStatus& status = navigator.Update(0.0, Pose2{}, spec, ranges.data());
  ASSERT_TRUE(status.has_path);
  EXPECT_NEAR(navigator.path().back().x, goal.x, 1e-9);
  EXPECT_NEAR(navigator.path().back().y, goal.y, 1e-9);
  EXPECT_NEAR(status.goal.x, goal.x, 1e-9);
  for (const Vec2& p : navigator.path()) {
    EXPECT_GE(Clearance(p, world), 0.141) << p.x << ", " << p.y;  // round the cylinders
  }
  EXPECT_FALSE(status.goal_reached);
}

TEST(NavigatorTest, ReplansAtOnceWhenAnObstacleBlocksThePathAndOtherwiseAtThePeriod) {
  Navigator navigator{NavigatorConfig{}};  // replan every 0.5 s, lookahead 2 m
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const std::vector<float> open(spec.beams, std::numeric_limits<float>::infinity());
  navigator.SetGoal({5.0, 0.0});
  navigator.Update(0.0, Pose2{}, spec, open.data());
  ASSERT_EQ(navigator.plans(), 1);
  navigator.Update(0.05, Pose2{}, spec, open.data());
  EXPECT_EQ(navigator.plans(), 1);  // nothing changed, period not over
  // A cylinder appears 1 m ahead on the path. Its cells were seen free twice (log-odds -0.8),
  // so the second return makes them occupied (+0.9): the replan follows at once, long before
  // the period is over.
  const std::vector<Circle> world = {{{1.0, 0.0}, 0.075}};
  const std::vector<float> blocked = ScanOf(world, Pose2{}, spec);
  navigator.Update(0.10, Pose2{}, spec, blocked.data());
  EXPECT_EQ(navigator.plans(), 1);
  navigator.Update(0.15, Pose2{}, spec, blocked.data());
  EXPECT_EQ(navigator.plans(), 2);
  EXPECT_DOUBLE_EQ(navigator.last_plan_time(), 0.15);
  for (const Vec2& p : navigator.path()) EXPECT_GE(Clearance(p, world), 0.141);
  // The new path is clear: no further replan until the period is over.
  navigator.Update(0.20, Pose2{}, spec, blocked.data());
  navigator.Update(0.60, Pose2{}, spec, blocked.data());
  EXPECT_EQ(navigator.plans(), 2);
  navigator.Update(0.65, Pose2{}, spec, blocked.data());
  EXPECT_EQ(navigator.plans(), 3);
}

TEST(NavigatorTest, EnclosedGoalHasNoPathAndIsRetriedOnlyAtThePeriod) {
  Navigator navigator{NavigatorConfig{}};
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  std::vector<Circle> ring;  // touching cylinders round the goal
  for (int k = 0; k < 42; ++k) {
    const double a = 2.0 * M_PI * k / 42.0;
    ring.push_back({Vec2{3.0, 0.0} + Vec2{std::cos(a), std::sin(a)} * 1.0, 0.075});
  }
  // Seen from four sides, so the whole ring is mapped.
  navigator.SetGoal({3.0, 0.0});
  for (const Pose2& pose : {Pose2{0.0, 0.0, 0.0}, Pose2{6.0, 0.0, M_PI}, Pose2{3.0, 3.0, -M_PI / 2},
                            Pose2{3.0, -3.0, M_PI / 2}}) {
    const std::vector<float> r = ScanOf(ring, pose, spec);
    navigator.Update(0.0, pose, spec, r.data());
  }
  const std::vector<float> ranges = ScanOf(ring, Pose2{}, spec);
  const int plans_before = navigator.plans();
  for (int k = 1; k <= 10; ++k) {
    const NavigationStatus& status = navigator.Update(0.05 * k, Pose2{}, spec, ranges.data());
    EXPECT_FALSE(status.has_path) << k;
    EXPECT_TRUE(status.path.empty());
  }
  EXPECT_EQ(navigator.plans(), plans_before + 1);  // at t = 0.5 only
}

TEST(NavigatorTest, GoalReachedWithinTheTolerance) {
  Navigator navigator{NavigatorConfig{}};  // 1 m
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const std::vector<float> open(spec.beams, std::numeric_limits<float>::infinity());
  navigator.SetGoal({2.0, 0.0});
  EXPECT_FALSE(navigator.Update(0.0, Pose2{0.9, 0.0, 0.0}, spec, open.data()).goal_reached);
  EXPECT_TRUE(navigator.Update(0.05, Pose2{1.0, 0.0, 0.0}, spec, open.data()).goal_reached);
  EXPECT_TRUE(navigator.Update(0.10, Pose2{2.5, 0.5, 0.0}, spec, open.data()).goal_reached);
}

TEST(NavigatorTest, StuckAfterTheProgressWindowAndResetByANewGoal) {
  Navigator navigator{NavigatorConfig{}};  // 10 s, 0.25 m
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const std::vector<float> open(spec.beams, std::numeric_limits<float>::infinity());
  navigator.SetGoal({5.0, 0.0});
  int k = 0;
  for (; k < 200; ++k) {  // 0 .. 9.95 s standing still
    ASSERT_FALSE(navigator.Update(k * kDt, Pose2{}, spec, open.data()).stuck) << k;
  }
  EXPECT_TRUE(navigator.Update(k * kDt, Pose2{}, spec, open.data()).stuck);
  navigator.SetGoal({5.0, 1.0});
  ++k;
  EXPECT_FALSE(navigator.Update(k * kDt, Pose2{}, spec, open.data()).stuck);
}

// A spread of BARN worlds across the difficulty range, with the four tightest for a 0.22 m disc
// following the path (265, 292, 163, 271: the robot passes 0.23 - 0.26 m from a cylinder).
TEST(NavigatorTest, DrivesThroughBarnWorldsClearOfTheCylinders) {
  const int worlds[] = {1, 50, 100, 151, 163, 200, 250, 265, 271, 292, 298, 299};
  for (int index : worlds) {
    absl::StatusOr<sim::BarnWorld> world = LoadWorld(index);
    ASSERT_TRUE(world.ok()) << world.status();
    Navigator navigator{NavigatorConfig{}};
    const Drive d = DriveThrough(*world, &navigator, 1.0, 600, static_cast<uint64_t>(index));
    EXPECT_TRUE(d.reached) << "world " << index << " after " << d.cycles << " cycles";
    EXPECT_EQ(d.cycles_without_path, 0) << "world " << index;
    // The robot's centre keeps the robot radius from every cylinder, up to 2 cm of grid
    // quantisation (grid_planner.h), and its collision box never touches one.
    EXPECT_GE(d.min_clearance, NavigatorConfig{}.planner.robot_radius - 0.02)
        << "world " << index << " at " << d.tightest.x << ", " << d.tightest.y;
    EXPECT_FALSE(d.box_contact) << "world " << index;
    // About 10 m at 1 m/s: a detour shows as extra cycles.
    EXPECT_LT(d.cycles, 260) << "world " << index;
    // Replanning at 2 Hz, plus the odd blocked path.
    EXPECT_LE(d.plans, d.cycles / 10 + 10) << "world " << index;
  }
}

TEST(NavigatorTest, NoAllocationPerCycleOnceWarm) {
  absl::StatusOr<sim::BarnWorld> world = LoadWorld(151);
  ASSERT_TRUE(world.ok()) << world.status();
  Navigator navigator{NavigatorConfig{}};
  // Warm up on a whole drive, then drive it again counting allocations inside Update only.
  ASSERT_TRUE(DriveThrough(*world, &navigator, 1.0, 600, 1).reached);
  const LidarSpec spec = LidarSpec::Ust10lx(30.0);
  const sim::LidarSimulator lidar(spec, 0.001);
  common::Rng rng(2);
  std::vector<float> ranges;
  Pose2 pose = world->start;
  navigator.SetGoal(world->goal);
  long allocations = 0;
  int cycles = 0;
  for (; cycles < 600; ++cycles) {
    lidar.Scan(pose, world->obstacles, rng, &ranges);
    g_allocations = 0;
    g_count_allocations = true;
    const NavigationStatus& status =
        navigator.Update(100.0 + cycles * kDt, pose, spec, ranges.data());
    g_count_allocations = false;
    allocations += g_allocations;
    if (status.goal_reached) break;
    pose = AdvanceAlong(navigator.path(), 1.0 * kDt, pose);
  }
  EXPECT_GT(cycles, 150);
  EXPECT_EQ(allocations, 0);
}

// All 200 shipped worlds (manual: --gtest_also_run_disabled_tests); prints one line per world.
TEST(NavigatorTest, DISABLED_AllWorlds) {
  int reached = 0, total = 0, contact = 0;
  double worst = 1.0, us = 0.0;
  for (int index = 1; index < 300; ++index) {
    if (index % 3 == 0) continue;  // held back (data/barn/README.md)
    absl::StatusOr<sim::BarnWorld> world = LoadWorld(index);
    ASSERT_TRUE(world.ok()) << world.status();
    Navigator navigator{NavigatorConfig{}};
    const Drive d = DriveThrough(*world, &navigator, 1.0, 1200, static_cast<uint64_t>(index));
    ++total;
    reached += d.reached ? 1 : 0;
    contact += d.box_contact ? 1 : 0;
    worst = std::min(worst, d.min_clearance);
    us += d.update_us;
    std::printf(
        "world %3d reached %d cycles %4d nopath %3d clearance %.3f at (%.2f, %.2f) box %d "
        "plans %3d update %.1f us\n",
        index, d.reached, d.cycles, d.cycles_without_path, d.min_clearance, d.tightest.x,
        d.tightest.y, d.box_contact, d.plans, d.update_us);
  }
  std::printf("reached %d / %d, box contact %d, worst clearance %.3f, mean update %.1f us\n",
              reached, total, contact, worst, us / total);
  EXPECT_EQ(reached, total);
}

}  // namespace
}  // namespace mirage::navigation
