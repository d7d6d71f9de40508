#include "core/remote/plan_ahead.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::remote {
namespace {

bool WithinSpeed(const robot::Twist& t) {
  return std::isfinite(t.v) && std::isfinite(t.w) && std::abs(t.v) <= planning::kMaxMeasuredSpeed &&
         std::abs(t.w) <= planning::kMaxMeasuredSpeed;
}

}  // namespace

absl::Status ValidateLookahead(const Lookahead& lookahead) {
  if (lookahead.in_flight.size() > static_cast<size_t>(kMaxInFlight)) {
    return absl::InvalidArgumentError(absl::StrCat("lookahead.in_flight has ",
                                                   lookahead.in_flight.size(),
                                                   " commands, at most ", kMaxInFlight));
  }
  double total = 0.0;
  for (size_t i = 0; i < lookahead.in_flight.size(); ++i) {
    const TimedCommand& c = lookahead.in_flight[i];
    if (!WithinSpeed(c.cmd)) {
      return absl::InvalidArgumentError(absl::StrCat("lookahead.in_flight[", i,
                                                     "].cmd must be finite and within ",
                                                     planning::kMaxMeasuredSpeed));
    }
    if (!(c.duration_s >= 0.0 && c.duration_s <= kMaxInFlightS)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "lookahead.in_flight[", i, "].duration_s must be in [0, ", kMaxInFlightS, "] s"));
    }
    total += c.duration_s;
  }
  if (total > kMaxInFlightS + 1e-9) {  // a sum of periods may pass 2 s by a rounding error
    return absl::InvalidArgumentError(
        absl::StrCat("lookahead.in_flight lasts ", total, " s, at most ", kMaxInFlightS, " s"));
  }
  if (lookahead.steps < 1 || lookahead.steps > kMaxHorizonSteps) {
    return absl::InvalidArgumentError(
        absl::StrCat("lookahead.horizon_steps must be in [1, ", kMaxHorizonSteps, "]"));
  }
  if (!(lookahead.period_s >= kMinHorizonPeriodS && lookahead.period_s <= kMaxHorizonPeriodS)) {
    return absl::InvalidArgumentError(absl::StrCat("lookahead.horizon_period_s must be in [",
                                                   kMinHorizonPeriodS, ", ", kMaxHorizonPeriodS,
                                                   "] s"));
  }
  return absl::OkStatus();
}

absl::StatusOr<PlanAheadOutput> PlanAhead(
    const planning::Planner& planner, const planning::PlanInput& input, const Lookahead& lookahead,
    const robot::Limits& limits, std::optional<std::chrono::steady_clock::time_point> deadline) {
  if (absl::Status st = planning::ValidatePlanInput(input); !st.ok()) return st;
  if (absl::Status st = ValidateLookahead(lookahead); !st.ok()) return st;
  // Between steps, since a step is one plan: a horizon stops within a plan of its deadline.
  auto passed = [&](size_t planned) -> absl::Status {
    if (!deadline || std::chrono::steady_clock::now() <= *deadline) return absl::OkStatus();
    return absl::DeadlineExceededError(absl::StrCat("the deadline passed after ", planned, " of ",
                                                    lookahead.steps,
                                                    " horizon steps were planned"));
  };
  if (absl::Status st = passed(0); !st.ok()) return st;
  PlanAheadOutput out;
  out.predicted = Predict(input.velocity, lookahead.in_flight, limits);
  const ScanMover mover(input.scan);
  absl::StatusOr<planning::PlanOutput> step = planner.Plan(MoveInput(input, out.predicted, &mover));
  if (!step.ok()) return step.status();
  out.first = *step;
  out.horizon.reserve(static_cast<size_t>(lookahead.steps));
  out.horizon.push_back(step->cmd);
  out.states.push_back(step->state);
  PredictedState state = out.predicted;
  while (static_cast<int>(out.horizon.size()) < lookahead.steps) {
    if (step->mode == planning::Mode::kGoalReached) {
      out.horizon.push_back(robot::Twist{});
      out.states.push_back(step->state);
      continue;
    }
    if (absl::Status st = passed(out.horizon.size()); !st.ok()) return st;
    state = PredictFrom(state, {TimedCommand{step->cmd, lookahead.period_s}}, limits);
    planning::PlanInput next = MoveInput(input, state, &mover);
    next.state = step->state;
    step = planner.Plan(next);
    if (!step.ok()) return step.status();
    out.horizon.push_back(step->cmd);
    out.states.push_back(step->state);
  }
  return out;
}

}  // namespace mirage::remote
