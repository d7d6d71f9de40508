#include "core/planning/hlsd_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/planning/local_goal.h"
#include "core/planning/planner_state.h"
#include "core/planning/scan_resampler.h"

namespace mirage::planning {
namespace {

// Per-thread working memory (Plan is const and may run on many threads at once).
struct HlsdScratch {
  std::vector<float> ranges;
  nn::PredictorScratch predictor;
};

double MicrosSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

absl::Status HlsdConfig::Validate() const {
  if (!(std::isfinite(max_speed) && max_speed > 0.0)) {
    return absl::InvalidArgumentError("hlsd max_speed must be positive (m/s)");
  }
  if (!(std::isfinite(local_goal_distance) && local_goal_distance > 0.0)) {
    return absl::InvalidArgumentError("hlsd local_goal_distance must be positive (m)");
  }
  if (!(std::isfinite(goal_tolerance) && goal_tolerance >= 0.0)) {
    return absl::InvalidArgumentError("hlsd goal_tolerance must be >= 0 (m)");
  }
  if (absl::Status s = check.Validate(); !s.ok()) return s;
  return recovery.Validate();
}

HlsdPlanner::HlsdPlanner(std::shared_ptr<const nn::Model> model, const HlsdConfig& config)
    : model_(std::move(model)),
      weights_(*model_),
      config_(config),
      state_owner_(StateKind::kHlsd, model_->name) {
  info_.name = model_->name;
  info_.kind = "hlsd";
  info_.version = ModelVersion(*model_);
  info_.lidar = model_->encoding.lidar;
  info_.safety = config.safety;
}

absl::StatusOr<PlanOutput> HlsdPlanner::Plan(const PlanInput& input) const {
  const auto start = std::chrono::steady_clock::now();
  if (absl::Status s = ValidatePlanInput(input); !s.ok()) return s;
  absl::StatusOr<PlannerState> state = DecodeState(input.state, state_owner_);
  if (!state.ok()) return state.status();
  ++state->cycle;

  PlanOutput out;
  const std::vector<geometry::Vec2> path = PathAhead(input.global_path);
  const geometry::Vec2 goal = WithinReach(input.goal);
  out.diagnostics.local_goal = LocalGoalDirection(path, goal, config_.local_goal_distance);
  if (goal.Norm() <= config_.goal_tolerance) {
    out.mode = Mode::kGoalReached;
    out.diagnostics.reason = "within the goal tolerance";
    const uint32_t cycle = state->cycle;
    *state = PlannerState{};
    state->cycle = cycle;
  } else {
    thread_local HlsdScratch scratch;
    scratch.ranges.resize(model_->encoding.lidar.beams);
    ScanResampler(model_->encoding.lidar).Resample(input.scan, scratch.ranges.data());
    robot::Twist cmd = weights_.Predict(scratch.ranges.data(), out.diagnostics.local_goal,
                                        input.velocity, &scratch.predictor);
    if (absl::Status s = CheckNetworkOutput(cmd, model_->name); !s.ok()) return s;
    double cap = config_.max_speed;
    if (input.max_speed > 0.0) cap = std::min(cap, input.max_speed);
    cmd.v = std::clamp(cmd.v, -cap, cap);
    if (config_.safety) {
      const SafetyCheck check(config_.check, input.scan);
      GuardedCommand g = Guard(check, config_.recovery, cmd, out.diagnostics.local_goal, &*state);
      out.cmd = g.cmd;
      out.mode = g.mode;
      out.diagnostics.collision_probability = g.collision_probability;
      out.diagnostics.reason = std::move(g.reason);
    } else {
      out.cmd = cmd;
    }
  }
  out.state = EncodeState(*state, state_owner_);
  out.diagnostics.compute_us = MicrosSince(start);
  return out;
}

}  // namespace mirage::planning
