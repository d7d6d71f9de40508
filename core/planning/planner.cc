#include "core/planning/planner.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::planning {
namespace {

constexpr size_t kMaxPathPoints = 10000;

bool Finite(geometry::Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

absl::string_view ModeName(Mode mode) {
  switch (mode) {
    case Mode::kFollow:
      return "follow";
    case Mode::kTurnInPlace:
      return "turn_in_place";
    case Mode::kSlowDown:
      return "slow_down";
    case Mode::kRecovery:
      return "recovery";
    case Mode::kGoalReached:
      return "goal_reached";
  }
  return "unknown";
}

absl::Status ValidatePlanInput(const PlanInput& input) {
  if (absl::Status s = input.scan.layout.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("scan layout: ", s.message()));
  }
  const size_t beams = static_cast<size_t>(input.scan.layout.beams);
  if (input.scan.ranges.size() != beams) {
    return absl::InvalidArgumentError(absl::StrCat("scan has ", input.scan.ranges.size(),
                                                   " ranges but its layout has ", beams, " beams"));
  }
  for (size_t i = 0; i < beams; ++i) {
    const float r = input.scan.ranges[i];
    if (std::isnan(r) || r < 0.0f) {
      return absl::InvalidArgumentError(
          absl::StrCat("scan range ", i, " is ", r, ": ranges must be >= 0 or +inf (no return)"));
    }
  }
  if (!Finite(input.goal)) return absl::InvalidArgumentError("goal is not finite");
  if (!(std::abs(input.velocity.v) <= kMaxMeasuredSpeed &&
        std::abs(input.velocity.w) <= kMaxMeasuredSpeed)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "velocity (", input.velocity.v, ", ", input.velocity.w, ") is not finite or over ",
        kMaxMeasuredSpeed, " m/s or rad/s: no ground robot's odometry reads that"));
  }
  if (!std::isfinite(input.max_speed) || input.max_speed < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_speed is ", input.max_speed, ": it must be >= 0 (0: no cap)"));
  }
  if (input.global_path.size() > kMaxPathPoints) {
    return absl::InvalidArgumentError(absl::StrCat("global path has ", input.global_path.size(),
                                                   " points; at most ", kMaxPathPoints));
  }
  for (size_t i = 0; i < input.global_path.size(); ++i) {
    if (!Finite(input.global_path[i])) {
      return absl::InvalidArgumentError(absl::StrCat("global path point ", i, " is not finite"));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckNetworkOutput(const robot::Twist& cmd, const std::string& model) {
  if (std::isfinite(cmd.v) && std::isfinite(cmd.w)) return absl::OkStatus();
  return absl::InternalError(absl::StrCat("model ", model, " computed a non-finite command (",
                                          cmd.v, ", ", cmd.w, ") for this input"));
}

}  // namespace mirage::planning
