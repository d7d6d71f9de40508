// Planning for the moment a remote command applies, and the command horizon.
#include "core/remote/plan_ahead.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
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

}  // namespace
}  // namespace mirage::remote
