// Planning for the moment a remote command applies, and the command horizon.
#include "core/remote/plan_ahead.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

namespace mirage::remote {
namespace {

// A planner that drives at the goal: v = 0.5, w = the goal's bearing, and records its inputs.
// Its state counts the calls, so the chain of states is visible. Within 0.2 m: goal reached.
class TowardsGoal final : public planning::Planner {
 public:
  absl::StatusOr<planning::PlanOutput> Plan(const planning::PlanInput& input) const override {
    inputs.push_back(input);
    planning::PlanOutput out;
    if (input.goal.Norm() < 0.2) {
      out.mode = planning::Mode::kGoalReached;
    } else {
      out.cmd = {0.5, std::atan2(input.goal.y, input.goal.x)};
    }
    out.state = input.state + "+";
    return out;
  }
  const planning::PlannerInfo& info() const override { return info_; }
  mutable std::vector<planning::PlanInput> inputs;

 private:
  planning::PlannerInfo info_;
};

planning::PlanInput Input(geometry::Vec2 goal) {
  planning::PlanInput input;
  input.scan = {geometry::LidarSpec::Ust10lx(), std::vector<float>(720, 2.0f)};
  input.goal = goal;
  input.velocity = {0.5, 0.0};
  return input;
}

TEST(PlanAheadTest, NothingInFlightPlansTheInputItself) {
  TowardsGoal planner;
  absl::StatusOr<PlanAheadOutput> out = PlanAhead(planner, Input({2.0, 1.0}), Lookahead{});
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(planner.inputs.size(), 1u);
  EXPECT_NEAR(planner.inputs[0].goal.x, 2.0, 1e-12);
  EXPECT_NEAR(planner.inputs[0].goal.y, 1.0, 1e-12);
  ASSERT_EQ(out->horizon.size(), 1u);
  EXPECT_EQ(out->horizon[0].w, out->first.cmd.w);
  EXPECT_EQ(out->first.state, "+");
}

TEST(PlanAheadTest, PlansFromThePoseTheCommandsInFlightLeadTo) {
  TowardsGoal planner;
  Lookahead ahead;
  ahead.in_flight = {{{0.5, 0.0}, 0.1}, {{0.5, 0.0}, 0.1}};  // 0.1 m straight on
  absl::StatusOr<PlanAheadOutput> out = PlanAhead(planner, Input({2.0, 0.0}), ahead);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_NEAR(out->predicted.pose.x, 0.1, 1e-9);
  EXPECT_NEAR(planner.inputs[0].goal.x, 1.9, 1e-9);
  EXPECT_NEAR(planner.inputs[0].velocity.v, 0.5, 1e-12);
}

TEST(PlanAheadTest, TheHorizonRollsThePlanForwardWithItsStates) {
  TowardsGoal planner;
  Lookahead ahead;
  ahead.steps = 5;
  ahead.period_s = 0.1;
  absl::StatusOr<PlanAheadOutput> out = PlanAhead(planner, Input({3.0, 1.5}), ahead);
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(out->horizon.size(), 5u);
  ASSERT_EQ(planner.inputs.size(), 5u);
  for (size_t k = 1; k < 5; ++k) {
    // Each step plans nearer the goal, turned towards it, with the previous step's state.
    EXPECT_LT(planner.inputs[k].goal.Norm(), planner.inputs[k - 1].goal.Norm()) << k;
    EXPECT_LT(std::abs(out->horizon[k].w), std::abs(out->horizon[k - 1].w) + 1e-12) << k;
    EXPECT_EQ(planner.inputs[k].state, std::string(k, '+')) << k;
  }
  EXPECT_EQ(out->first.state, "+");  // the state to send next: after the first step
  ASSERT_EQ(out->states.size(), 5u);
  for (size_t k = 0; k < 5; ++k) EXPECT_EQ(out->states[k], std::string(k + 1, '+')) << k;
}

TEST(PlanAheadTest, AGoalReachedInTheHorizonEndsItWithZeros) {
  TowardsGoal planner;
  Lookahead ahead;
  ahead.steps = 10;
  ahead.period_s = 0.2;
  absl::StatusOr<PlanAheadOutput> out = PlanAhead(planner, Input({0.45, 0.0}), ahead);
  ASSERT_TRUE(out.ok()) << out.status();
  ASSERT_EQ(out->horizon.size(), 10u);
  EXPECT_GT(out->horizon[0].v, 0.0);
  EXPECT_LT(planner.inputs.size(), 10u);
  EXPECT_EQ(out->horizon.back().v, 0.0);
  EXPECT_EQ(out->horizon.back().w, 0.0);
  // The zero steps keep the state of the step that reached the goal.
  ASSERT_EQ(out->states.size(), 10u);
  EXPECT_EQ(out->states.back(), std::string(planner.inputs.size(), '+'));
}

TEST(PlanAheadTest, InvalidLookaheadsAreRefusedNamingTheField) {
  TowardsGoal planner;
  const planning::PlanInput input = Input({1.0, 0.0});
  struct Case {
    Lookahead ahead;
    const char* says;
  };
  Lookahead too_many;
  too_many.in_flight.assign(kMaxInFlight + 1, TimedCommand{{0.1, 0.0}, 0.01});
  Lookahead nan_cmd;
  nan_cmd.in_flight = {{{std::nan(""), 0.0}, 0.05}};
  Lookahead fast;
  fast.in_flight = {{{0.0, 1e9}, 0.05}};
  Lookahead negative;
  negative.in_flight = {{{0.1, 0.0}, -0.05}};
  Lookahead too_long;
  too_long.in_flight = {{{0.1, 0.0}, 1.5}, {{0.1, 0.0}, 1.5}};
  Lookahead steps;
  steps.steps = kMaxHorizonSteps + 1;
  Lookahead no_steps;
  no_steps.steps = 0;
  Lookahead period;
  period.period_s = std::nan("");
  for (const Case& c :
       {Case{too_many, "lookahead.in_flight has"}, Case{nan_cmd, "lookahead.in_flight[0].cmd"},
        Case{fast, "lookahead.in_flight[0].cmd"},
        Case{negative, "lookahead.in_flight[0].duration_s"},
        Case{too_long, "lookahead.in_flight lasts"}, Case{steps, "lookahead.horizon_steps"},
        Case{no_steps, "lookahead.horizon_steps"}, Case{period, "lookahead.horizon_period_s"}}) {
    absl::StatusOr<PlanAheadOutput> out = PlanAhead(planner, input, c.ahead);
    ASSERT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument) << c.says;
    EXPECT_NE(out.status().message().find(c.says), std::string::npos) << out.status();
  }
  EXPECT_TRUE(planner.inputs.empty());  // nothing was planned from invalid input
}

TEST(PlanAheadTest, InvalidPlanInputIsRefusedBeforePlanning) {
  TowardsGoal planner;
  planning::PlanInput input = Input({1.0, 0.0});
  input.scan.ranges.pop_back();
  EXPECT_EQ(PlanAhead(planner, input, Lookahead{}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(planner.inputs.empty());
}

// TowardsGoal that sleeps 'nap' in its call number 'slow_call' (0-based).
class SlowOnce final : public planning::Planner {
 public:
  SlowOnce(size_t slow_call, std::chrono::milliseconds nap) : slow_call_(slow_call), nap_(nap) {}
  absl::StatusOr<planning::PlanOutput> Plan(const planning::PlanInput& input) const override {
    if (calls++ == slow_call_) std::this_thread::sleep_for(nap_);
    return inner_.Plan(input);
  }
  const planning::PlannerInfo& info() const override { return inner_.info(); }
  mutable size_t calls = 0;

 private:
  TowardsGoal inner_;
  size_t slow_call_;
  std::chrono::milliseconds nap_;
};

// The deadline is checked between steps: a horizon whose third plan outlasts it stops there,
// saying so, instead of planning the 17 steps left for an answer that would be late.
TEST(PlanAheadTest, ADeadlineStopsTheHorizonBetweenSteps) {
  Lookahead ahead;
  ahead.steps = kMaxHorizonSteps;
  const planning::PlanInput input = Input({50.0, 0.0});
  SlowOnce slow(2, std::chrono::milliseconds(250));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  absl::StatusOr<PlanAheadOutput> out = PlanAhead(slow, input, ahead, robot::Limits{}, deadline);
  ASSERT_EQ(out.status().code(), absl::StatusCode::kDeadlineExceeded) << out.status();
  EXPECT_NE(out.status().message().find("after 3 of 20 horizon steps"), std::string::npos)
      << out.status();
  EXPECT_EQ(slow.calls, 3u);

  // Passed already: nothing is planned. Far off: every step is.
  SlowOnce late(99, std::chrono::milliseconds(0));
  out = PlanAhead(late, input, ahead, robot::Limits{}, std::chrono::steady_clock::now());
  ASSERT_EQ(out.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_NE(out.status().message().find("after 0 of 20"), std::string::npos) << out.status();
  EXPECT_EQ(late.calls, 0u);
  out = PlanAhead(late, input, ahead, robot::Limits{},
                  std::chrono::steady_clock::now() + std::chrono::seconds(10));
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->horizon.size(), 20u);
}

// The sizes that set a horizon's cost are bounded per step: a 100000-beam scan is planned on
// as kMaxMovedBeams bins of the same field of view, each keeping its nearest return (a post
// 1 m away among returns 3 m away stays where it is), and a 10000-point path as 1000 of its
// points from its first to its last. A real sensor's scan is planned on as it is.
TEST(PlanAheadTest, LargeScansAndLongPathsAreBoundedForEveryStep) {
  constexpr int kBeams = 100000;
  planning::PlanInput input = Input({4.0, 0.0});
  input.scan.layout.beams = kBeams;
  input.scan.layout.range_max = 30.0;
  input.scan.layout.angle_increment = 2.0 * 2.35619449 / (kBeams - 1);
  input.scan.ranges.assign(kBeams, 3.0f);
  const std::vector<int> posts = {0, 777, 24000, 50001, 99999};
  for (int i : posts) input.scan.ranges[static_cast<size_t>(i)] = 1.0f;
  for (int i = 0; i < 10000; ++i) input.global_path.push_back({4.0 * i / 9999.0, 0.0});
  TowardsGoal planner;
  ASSERT_TRUE(PlanAhead(planner, input, Lookahead{}).ok());
  const planning::Scan& seen = planner.inputs.at(0).scan;
  ASSERT_EQ(seen.layout.beams, kMaxMovedBeams);
  ASSERT_EQ(seen.ranges.size(), static_cast<size_t>(kMaxMovedBeams));
  const geometry::LidarSpec& in = input.scan.layout;
  const double fov = in.angle_increment * kBeams;
  EXPECT_NEAR(seen.layout.angle_increment * kMaxMovedBeams, fov, 1e-9);
  EXPECT_NEAR(seen.layout.angle_min - 0.5 * seen.layout.angle_increment,
              in.angle_min - 0.5 * in.angle_increment, 1e-9);
  // Nothing moved: each bin reads its nearest return, the post in its bin, 3 m elsewhere.
  std::vector<float> expected(static_cast<size_t>(kMaxMovedBeams), 3.0f);
  for (int i : posts) {
    size_t bin = 0;  // bin k holds the beams [k * n / bins, (k + 1) * n / bins)
    while ((bin + 1) * kBeams / kMaxMovedBeams <= static_cast<size_t>(i)) ++bin;
    expected[bin] = 1.0f;
  }
  EXPECT_EQ(seen.ranges, expected);
  const std::vector<geometry::Vec2>& path = planner.inputs[0].global_path;
  ASSERT_EQ(path.size(), static_cast<size_t>(kMaxMovedPathPoints));
  EXPECT_EQ(path.front().x, 0.0);
  EXPECT_NEAR(path.back().x, 4.0, 1e-12);
  for (size_t j = 1; j < path.size(); ++j) EXPECT_GT(path[j].x, path[j - 1].x) << j;

  // 1081 beams (a UST-20LX): kept as they are.
  planning::PlanInput real = Input({4.0, 0.0});
  real.scan.layout.beams = 1081;
  real.scan.layout.angle_increment = 2.0 * 2.35619449 / 1080.0;
  real.scan.ranges.assign(1081, 2.0f);
  TowardsGoal sensor;
  ASSERT_TRUE(PlanAhead(sensor, real, Lookahead{}).ok());
  EXPECT_EQ(sensor.inputs.at(0).scan.layout.beams, 1081);
  EXPECT_EQ(sensor.inputs[0].scan.ranges, real.scan.ranges);
}

}  // namespace
}  // namespace mirage::remote
