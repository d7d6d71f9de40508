#include "core/eval/closed_loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "core/planning/dwa_planner.h"
#include "tests/support/barn_dir.h"

namespace mirage::eval {
namespace {

using ::testing::HasSubstr;

// Test fixture, not shipped: a Planner that answers with a scripted function of the request
// and the call number, and keeps a copy of every request it was given.
class ScriptedPlanner : public planning::Planner {
 public:
  using Script =
      std::function<absl::StatusOr<planning::PlanOutput>(const planning::PlanInput&, int call)>;
  explicit ScriptedPlanner(Script script) : script_(std::move(script)) {
    info_.name = "scripted";
    info_.kind = "test";
    info_.version = "test";
  }

  absl::StatusOr<planning::PlanOutput> Plan(const planning::PlanInput& input) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    inputs_.push_back(input);
    return script_(input, static_cast<int>(inputs_.size()) - 1);
  }
  const planning::PlannerInfo& info() const override { return info_; }
  const std::vector<planning::PlanInput>& inputs() const { return inputs_; }

 private:
  Script script_;
  planning::PlannerInfo info_;
  mutable std::mutex mutex_;
  mutable std::vector<planning::PlanInput> inputs_;
};

planning::PlanOutput Command(double v, double w, planning::Mode mode = planning::Mode::kFollow) {
  planning::PlanOutput out;
  out.cmd = {v, w};
  out.mode = mode;
  return out;
}

// Drives at 'v' turning towards the robot-frame goal.
planning::PlanOutput TowardsGoal(const planning::PlanInput& in, double v = 1.0) {
  return Command(v, 2.0 * std::atan2(in.goal.y, in.goal.x));
}

// An open world: start at 'start', goal 'distance' m ahead of it, optional cylinders.
sim::BarnWorld OpenWorld(geometry::Pose2 start = {0.0, 0.0, M_PI / 2}, double distance = 10.0,
                         std::vector<geometry::Circle> obstacles = {}) {
  sim::BarnWorld w;
  w.index = 7;
  w.start = start;
  w.goal = start.Transform({distance, 0.0});
  w.goal_tolerance = 1.0;
  w.time_limit = 100.0;
  w.optimal_time_official = distance / 2.0;
  w.obstacles = std::move(obstacles);
  return w;
}

TEST(ClosedLoopTest, TheStateBytesComeBackTheNextCycle) {
  // The planner counts its calls in the state it returns.
  const ScriptedPlanner planner([](const planning::PlanInput& in, int) {
    int count = 0;
    if (!in.state.empty()) {
      EXPECT_TRUE(absl::SimpleAtoi(in.state, &count)) << in.state;
    }
    planning::PlanOutput out = TowardsGoal(in);
    out.state = std::to_string(count + 1);
    return out;
  });
  const RunRecord r = RunClosedLoop(OpenWorld(), planner, ClosedLoopConfig{}, 3);
  ASSERT_TRUE(r.result.success);
  EXPECT_EQ(r.seed, 3u);
  EXPECT_EQ(r.world, 7);
  ASSERT_EQ(static_cast<int>(planner.inputs().size()), r.cycles);
  EXPECT_EQ(r.cycles, r.result.steps);
  EXPECT_EQ(planner.inputs()[0].state, "") << "the first cycle has no state";
  for (size_t k = 1; k < planner.inputs().size(); ++k) {
    ASSERT_EQ(planner.inputs()[k].state, std::to_string(k)) << "cycle " << k;
  }
  EXPECT_EQ(r.plan_errors, 0);
  EXPECT_EQ(r.mode_counts[static_cast<int>(planning::Mode::kFollow)], r.cycles);
}

TEST(ClosedLoopTest, RequestsAreInTheRobotFrame) {
  // The robot starts at (1, 2) heading 0.3 rad, the goal 8 m straight ahead, a cylinder 3 m
  // ahead and 1.5 m to the left (robot frame). The planner never moves the robot.
  const geometry::Pose2 start{1.0, 2.0, 0.3};
  const geometry::Vec2 cylinder = start.Transform({3.0, 1.5});
  sim::BarnWorld world = OpenWorld(start, 8.0, {{cylinder, 0.075}});
  world.time_limit = 0.5;
  ClosedLoopConfig config;
  config.episode.lidar.mount = {0.1, 0.0, 0.0};
  config.max_speed = 0.7;
  const ScriptedPlanner planner([](const planning::PlanInput&, int) { return Command(0.0, 0.0); });
  const RunRecord r = RunClosedLoop(world, planner, config, 1);
  EXPECT_TRUE(r.result.timeout);
  ASSERT_FALSE(planner.inputs().empty());
  const planning::PlanInput& in = planner.inputs()[0];
  EXPECT_NEAR(in.goal.x, 8.0, 1e-9) << "a goal straight ahead arrives as +x";
  EXPECT_NEAR(in.goal.y, 0.0, 1e-9);
  EXPECT_EQ(in.max_speed, 0.7);
  // The scan keeps the episode's layout, mount included, and its ranges are from the sensor.
  EXPECT_EQ(in.scan.layout.beams, config.episode.lidar.beams);
  EXPECT_EQ(in.scan.layout.mount.x, 0.1);
  EXPECT_EQ(in.scan.layout.range_max, config.episode.lidar.range_max);
  ASSERT_EQ(static_cast<int>(in.scan.ranges.size()), in.scan.layout.beams);
  const geometry::Vec2 from_sensor = geometry::Vec2{3.0, 1.5} - geometry::Vec2{0.1, 0.0};
  const double bearing = std::atan2(from_sensor.y, from_sensor.x);
  const int beam = static_cast<int>(
      std::lround((bearing - in.scan.layout.angle_min) / in.scan.layout.angle_increment));
  EXPECT_NEAR(in.scan.ranges[beam], from_sensor.Norm() - 0.075, 0.01);
  EXPECT_TRUE(std::isinf(in.scan.ranges[0])) << "nothing behind the robot";
  // The global path leads from the robot to the goal, straight ahead in an open world.
  ASSERT_FALSE(in.global_path.empty());
  EXPECT_LT(in.global_path.front().Norm(), 0.3);
  EXPECT_NEAR(in.global_path.back().x, 8.0, 0.3);
  EXPECT_NEAR(in.global_path.back().y, 0.0, 0.3);
  for (const geometry::Vec2& p : in.global_path) EXPECT_GT(p.x, -0.3);
}

TEST(ClosedLoopTest, TheMeasuredVelocityIsPassedOn) {
  sim::BarnWorld world = OpenWorld();
  const ScriptedPlanner planner([](const planning::PlanInput&, int) { return Command(0.5, 0.0); });
  const RunRecord r = RunClosedLoop(world, planner, ClosedLoopConfig{}, 1);
  ASSERT_TRUE(r.result.success);
  // The robot accelerates at 2 m/s^2: 0.1 m/s more per 0.05 s cycle, up to 0.5.
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(planner.inputs()[k].velocity.v, std::min(0.1 * k, 0.5), 1e-9) << k;
  }
}

TEST(ClosedLoopTest, WithoutTheGlobalPathOnlyTheGoalIsSent) {
  ClosedLoopConfig config;
  config.global_path = false;
  const ScriptedPlanner planner([](const planning::PlanInput& in, int) { return TowardsGoal(in); });
  const RunRecord r = RunClosedLoop(OpenWorld(), planner, config, 1);
  ASSERT_TRUE(r.result.success);
  for (const planning::PlanInput& in : planner.inputs()) ASSERT_TRUE(in.global_path.empty());
}

TEST(ClosedLoopTest, PlanErrorsStopTheRobotAndAreCounted) {
  // Full speed ahead, except that cycles 20..39 fail. The state is cleared after a failure.
  const ScriptedPlanner planner(
      [](const planning::PlanInput& in, int call) -> absl::StatusOr<planning::PlanOutput> {
        if (call >= 20 && call < 40) return absl::InvalidArgumentError("scripted failure");
        planning::PlanOutput out = TowardsGoal(in);
        out.state = "s";
        return out;
      });
  const RunRecord r = RunClosedLoop(OpenWorld(), planner, ClosedLoopConfig{}, 1);
  EXPECT_TRUE(r.result.success) << "the run goes on after the failures";
  EXPECT_EQ(r.plan_errors, 20);
  EXPECT_THAT(r.first_error, HasSubstr("scripted failure"));
  EXPECT_THAT(r.first_error, HasSubstr("t = 1.00 s"));
  const std::vector<planning::PlanInput>& in = planner.inputs();
  EXPECT_NEAR(in[20].velocity.v, 1.0, 1e-9);
  // Stopped within 0.5 s (2 m/s^2), and still stopped when the planner answers again.
  EXPECT_NEAR(in[30].velocity.v, 0.0, 1e-9);
  EXPECT_NEAR(in[40].velocity.v, 0.0, 1e-9);
  EXPECT_EQ(in[20].state, "s");
  EXPECT_EQ(in[21].state, "") << "the request after a failure starts afresh";
  EXPECT_EQ(in[40].state, "");
  EXPECT_EQ(in[41].state, "s");
  int modes = 0;
  for (int m : r.mode_counts) modes += m;
  EXPECT_EQ(modes, r.cycles - r.plan_errors);
}

TEST(ClosedLoopTest, ANonFiniteCommandCountsAsAnError) {
  sim::BarnWorld world = OpenWorld();
  world.time_limit = 1.0;
  const ScriptedPlanner planner(
      [](const planning::PlanInput&, int) { return Command(std::nan(""), 0.0); });
  const RunRecord r = RunClosedLoop(world, planner, ClosedLoopConfig{}, 1);
  EXPECT_TRUE(r.result.timeout);
  EXPECT_EQ(r.plan_errors, r.cycles);
  EXPECT_THAT(r.first_error, HasSubstr("non-finite command"));
  EXPECT_EQ(r.path_length, 0.0) << "the robot was held still";
}

TEST(ClosedLoopTest, ModesAreCountedPerCycle) {
  const ScriptedPlanner planner([](const planning::PlanInput& in, int call) {
    planning::PlanOutput out = TowardsGoal(in);
    out.mode = static_cast<planning::Mode>(call % kModeCount);
    return out;
  });
  const RunRecord r = RunClosedLoop(OpenWorld(), planner, ClosedLoopConfig{}, 1);
  ASSERT_GT(r.cycles, 2 * kModeCount);
  for (int m = 0; m < kModeCount; ++m) {
    EXPECT_EQ(r.mode_counts[m], (r.cycles - m + kModeCount - 1) / kModeCount) << m;
  }
}

TEST(ClosedLoopTest, PathLengthAndComputeTimes) {
  const ScriptedPlanner planner([](const planning::PlanInput&, int) { return Command(1.0, 0.0); });
  const RunRecord r = RunClosedLoop(OpenWorld(), planner, ClosedLoopConfig{}, 1);
  ASSERT_TRUE(r.result.success);
  EXPECT_NEAR(r.path_length, 9.0, 0.01) << "straight to the 1 m goal circle 10 m away";
  EXPECT_GT(r.compute_us_p50, 0.0);
  EXPECT_GE(r.compute_us_p99, r.compute_us_p50);
}

TEST(ClosedLoopTest, AStuckRobotIsCountedAndTheRunGoesOn) {
  sim::BarnWorld world = OpenWorld();
  world.time_limit = 15.0;
  ClosedLoopConfig config;
  config.navigator.progress.window_s = 5.0;
  const ScriptedPlanner planner([](const planning::PlanInput&, int) { return Command(0.0, 0.0); });
  const RunRecord r = RunClosedLoop(world, planner, config, 1);
  EXPECT_TRUE(r.result.timeout);
  EXPECT_EQ(r.stuck_events, 1);
  // Stuck from about 5 s to the end at 15 s.
  EXPECT_NEAR(r.stuck_cycles, 200, 5);
  EXPECT_EQ(r.cycles, 300);
  EXPECT_EQ(r.path_length, 0.0);
}

TEST(ClosedLoopTest, DwaCrossesABarnWorld) {
  absl::StatusOr<sim::BarnWorld> world =
      sim::LoadBarnWorld(mirage::testing::BarnDir() + "/worlds/world_001.txt",
                         mirage::testing::BarnDir() + "/containment_walls.txt");
  ASSERT_TRUE(world.ok()) << world.status();
  const planning::DwaPlanner dwa(planning::DwaConfig{}, geometry::LidarSpec::Ust10lx(30.0));
  const RunRecord r = RunClosedLoop(*world, dwa, ClosedLoopConfig{}, 1);
  EXPECT_TRUE(r.result.success) << "collision " << r.result.collision << " time " << r.result.time;
  EXPECT_EQ(r.plan_errors, 0) << r.first_error;
  EXPECT_GT(r.path_length, 9.0);
  EXPECT_EQ(r.no_path_cycles, 0);
}

}  // namespace
}  // namespace mirage::eval
