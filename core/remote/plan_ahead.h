#ifndef MIRAGE_CORE_REMOTE_PLAN_AHEAD_H_
#define MIRAGE_CORE_REMOTE_PLAN_AHEAD_H_

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/planning/planner.h"
#include "core/remote/prediction.h"
#include "core/remote/timed_command.h"
#include "core/robot/unicycle.h"

namespace mirage::remote {

// Planning for a command that reaches the robot later than its scan was taken (a planner
// across a network). The robot says what it will do meanwhile - 'in_flight', the commands it
// carries out from the scan until this answer's first command applies - and how long a command
// horizon it wants: 'steps' commands of 'period_s' seconds each.
struct Lookahead {
  std::vector<TimedCommand> in_flight;
  int steps = 1;
  double period_s = 0.05;
};

// Bounds of a Lookahead (its work is set by these, not by its values).
inline constexpr int kMaxInFlight = 64;       // commands
inline constexpr double kMaxInFlightS = 2.0;  // seconds in all
inline constexpr int kMaxHorizonSteps = 20;   // commands
inline constexpr double kMinHorizonPeriodS = 0.01;
inline constexpr double kMaxHorizonPeriodS = 1.0;

// InvalidArgument naming the first problem: more than kMaxInFlight commands, a command that is
// not finite or faster than planning::kMaxMeasuredSpeed, a negative or non-finite duration, more
// than kMaxInFlightS seconds in all, steps outside [1, kMaxHorizonSteps], a period outside
// [kMinHorizonPeriodS, kMaxHorizonPeriodS].
absl::Status ValidateLookahead(const Lookahead& lookahead);

struct PlanAheadOutput {
  planning::PlanOutput first;         // the answer for the predicted state (its state: the
                                      // planner state to send with the next request)
  std::vector<robot::Twist> horizon;  // 'steps' commands; horizon[0] == first.cmd
  std::vector<std::string> states;    // the planner state after each step; states[0] ==
                                      // first.state (a zero step after a goal keeps the last)
  PredictedState predicted;           // where the first command applies (scan frame)
};

// Predicts the robot's state when the answer applies (Predict over 'in_flight' within 'limits'
// - the robot's own, a Jackal's by default), moves the input there (MoveInput) and plans; then
// rolls the plan forward: each next step is planned from the state the previous command leads
// to in one period, on the same scan moved there, with the previous step's planner state. The
// steps stop early at a command the planner reports as a goal reached (the rest are zero).
// The work is bounded by the sizes: each step plans on a scan of at most kMaxMovedBeams beams
// and a path of at most kMaxMovedPathPoints points (MoveInput). With a 'deadline', it is
// checked before each step: once it has passed, DeadlineExceeded saying how many of the steps
// were planned (the caller's answer would be late; the rest is not planned).
// Errors: ValidatePlanInput's, ValidateLookahead's, the deadline's and the planner's.
absl::StatusOr<PlanAheadOutput> PlanAhead(
    const planning::Planner& planner, const planning::PlanInput& input, const Lookahead& lookahead,
    const robot::Limits& limits = robot::Limits{},
    std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt);

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_PLAN_AHEAD_H_
