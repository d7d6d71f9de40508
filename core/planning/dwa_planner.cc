#include "core/planning/dwa_planner.h"

#include "core/planning/dwa_geometry.h"
#include "core/planning/dwa_rollouts.h"
#include "core/planning/dwa_scoring.h"
#include "core/planning/local_goal.h"

#include <cassert>
#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace mirage::planning {

using dwa_internal::Bounds;
using dwa_internal::Box;
using dwa_internal::BoxPose;
using dwa_internal::BuildRollouts;
using dwa_internal::Candidate;
using dwa_internal::CentreAt;
using dwa_internal::CheckRollouts;
using dwa_internal::DynamicWindow;
using dwa_internal::FiniteNonNegative;
using dwa_internal::FinitePositive;
using dwa_internal::FirstInView;
using dwa_internal::FootprintTest;
using dwa_internal::GatherReturns;
using dwa_internal::kMaxSamplesPerAxis;
using dwa_internal::kMaxSteps;
using dwa_internal::MakeBox;
using dwa_internal::MakeDynamicWindow;
using dwa_internal::MakeObstacleIndex;
using dwa_internal::ObstacleIndex;
using dwa_internal::OriginClearance;
using dwa_internal::RankCandidates;
using dwa_internal::Recover;
using dwa_internal::Scratch;
using dwa_internal::ShrinkIfSqueezed;
using dwa_internal::Targets;
using geometry::Vec2;

absl::Status DwaConfig::Validate() const {
  if (absl::Status s = limits.Validate(); !s.ok()) return s;
  if (absl::Status s = footprint.Validate(); !s.ok()) return s;
  if (!FinitePositive(max_speed) || max_speed > limits.v_max) {
    return absl::InvalidArgumentError(absl::StrCat(
        "dwa max_speed must be in (0, limits.v_max = ", limits.v_max, "], got ", max_speed));
  }
  if (!std::isfinite(min_speed) || min_speed < limits.v_min || min_speed >= max_speed) {
    return absl::InvalidArgumentError(absl::StrCat("dwa min_speed must be in [limits.v_min = ",
                                                   limits.v_min, ", max_speed), got ", min_speed));
  }
  if (!FinitePositive(control_period) || control_period > 1.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("dwa control_period must be in (0, 1] s, got ", control_period));
  }
  if (v_samples < 1 || w_samples < 1 || v_samples > kMaxSamplesPerAxis ||
      w_samples > kMaxSamplesPerAxis) {
    return absl::InvalidArgumentError(absl::StrCat("dwa v_samples and w_samples must be in [1, ",
                                                   kMaxSamplesPerAxis, "], got ", v_samples,
                                                   " and ", w_samples));
  }
  if (!FinitePositive(sim_time) || !FinitePositive(sim_step) || sim_step > sim_time ||
      sim_time / sim_step > kMaxSteps) {
    return absl::InvalidArgumentError(
        absl::StrCat("dwa needs 0 < sim_step <= sim_time and at most ", kMaxSteps,
                     " steps, got sim_time ", sim_time, " and sim_step ", sim_step));
  }
  if (!FinitePositive(sim_granularity)) {
    return absl::InvalidArgumentError(
        absl::StrCat("dwa sim_granularity must be positive, got ", sim_granularity));
  }
  for (double w : {heading_weight, clearance_weight, velocity_weight, path_weight}) {
    if (!FiniteNonNegative(w)) {
      return absl::InvalidArgumentError(absl::StrCat("dwa weights must be >= 0, got ", w));
    }
  }
  if (!FinitePositive(clearance_cap) || !FinitePositive(local_goal_distance) ||
      !FiniteNonNegative(goal_tolerance)) {
    return absl::InvalidArgumentError(
        "dwa clearance_cap and local_goal_distance must be positive and goal_tolerance >= 0");
  }
  if (normalization != DwaNormalization::kMinMax && normalization != DwaNormalization::kSum) {
    return absl::InvalidArgumentError("dwa normalization is not a known mode");
  }
  if (!FinitePositive(recovery_w) || recovery_w > limits.w_max) {
    return absl::InvalidArgumentError(absl::StrCat(
        "dwa recovery_w must be in (0, limits.w_max = ", limits.w_max, "], got ", recovery_w));
  }
  if (!FiniteNonNegative(forward_point_distance)) {
    return absl::InvalidArgumentError(
        absl::StrCat("dwa forward_point_distance must be >= 0, got ", forward_point_distance));
  }
  if (!FiniteNonNegative(link_distance)) {
    return absl::InvalidArgumentError(
        absl::StrCat("dwa link_distance must be >= 0, got ", link_distance));
  }
  if (!std::isfinite(grid_resolution) || grid_resolution < 0.005 || grid_resolution > 0.5) {
    return absl::InvalidArgumentError(
        absl::StrCat("dwa grid_resolution must be in [0.005, 0.5] m, got ", grid_resolution));
  }
  return absl::OkStatus();
}

DwaPlanner::DwaPlanner(const DwaConfig& config, const geometry::LidarSpec& lidar)
    : config_(config) {
  assert(config.Validate().ok());
  info_.name = "dwa";
  info_.kind = "dwa";
  info_.version = "builtin";
  info_.lidar = lidar;
  info_.safety = true;  // every command's rollout is collision checked
  if (lidar.Validate().ok()) {
    beam_cos_.resize(lidar.beams);
    beam_sin_.resize(lidar.beams);
    for (int i = 0; i < lidar.beams; ++i) {
      beam_cos_[i] = std::cos(lidar.BeamAngle(i));
      beam_sin_[i] = std::sin(lidar.BeamAngle(i));
    }
  }
}

namespace {

// Per-call working memory, one per thread (the planner itself stays immutable).
Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// Refuses what ValidatePlanInput refuses, and state bytes (DWA keeps none).
absl::Status ValidateDwaInput(const PlanInput& input) {
  if (absl::Status s = ValidatePlanInput(input); !s.ok()) return s;
  if (!input.state.empty()) {
    return absl::InvalidArgumentError(
        "dwa keeps no state between cycles, but the request carries state bytes");
  }
  return absl::OkStatus();
}

// The local goal, as the other planners pick it (local_goal.h): the first point of the path
// ahead farther than local_goal_distance, the path's end when none is, or the goal without a
// path. Both within the planning reach: a far goal is a direction.
Targets FindTargets(const PlanInput& input, double local_goal_distance) {
  Targets t;
  t.path = PathAhead(input.global_path);
  t.goal = WithinReach(input.goal);
  t.path_last = LocalGoalIndex(t.path, local_goal_distance);
  t.local_goal = t.path.empty() ? t.goal : t.path[t.path_last];
  return t;
}

}  // namespace

// One cycle: the targets, the dynamic window's rollouts, the obstacle set from the scan, the
// collision check, then the best admissible sample in view of the scan, or recovery.
absl::StatusOr<PlanOutput> DwaPlanner::Plan(const PlanInput& input) const {
  const auto t_start = std::chrono::steady_clock::now();
  if (absl::Status s = ValidateDwaInput(input); !s.ok()) return s;
  const DwaConfig& cfg = config_;
  PlanOutput out;
  auto finish = [&]() -> PlanOutput {
    out.diagnostics.compute_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_start)
            .count();
    return std::move(out);
  };

  const Targets targets = FindTargets(input, cfg.local_goal_distance);
  const double lg_norm = targets.local_goal.Norm();
  out.diagnostics.local_goal =
      lg_norm > 1e-9 ? targets.local_goal * (1.0 / lg_norm) : Vec2{1.0, 0.0};
  if (targets.goal.Norm() <= cfg.goal_tolerance) {
    out.mode = Mode::kGoalReached;
    out.diagnostics.reason = "within goal_tolerance of the goal";
    return finish();
  }

  const DynamicWindow window = MakeDynamicWindow(cfg, input);
  Box box =
      MakeBox(cfg.footprint.HalfLength(), cfg.footprint.HalfWidth(), cfg.footprint.centre_offset_x);
  Scratch& scr = ThreadScratch();
  const Bounds bounds = BuildRollouts(cfg, window, box, scr);
  ObstacleIndex index = MakeObstacleIndex(cfg, box, bounds, scr);
  const geometry::LidarSpec& layout = input.scan.layout;
  const bool cached = layout.beams == info_.lidar.beams &&
                      layout.angle_min == info_.lidar.angle_min &&
                      layout.angle_increment == info_.lidar.angle_increment &&
                      static_cast<int>(beam_cos_.size()) == layout.beams;
  GatherReturns(input.scan, cached ? beam_cos_.data() : nullptr,
                cached ? beam_sin_.data() : nullptr, cfg.link_distance, index, scr);
  index.Build();

  const BoxPose origin = CentreAt(box, 0.0, 0.0, 1.0, 0.0);
  if (const std::optional<double> shrink = ShrinkIfSqueezed(index, origin, &box)) {
    out.diagnostics.reason =
        absl::StrFormat("footprint touches the scan; shrunk by %.3f m this cycle", *shrink);
  }
  const FootprintTest test(box, index);
  const double origin_clearance = OriginClearance(test, origin);
  CheckRollouts(cfg, window, box, test, origin_clearance, targets, scr);
  if (scr.admissible.empty()) {
    Recover(cfg, window, box, test, origin_clearance, targets.local_goal,
            "no collision-free velocity in the window", &out);
    return finish();
  }

  RankCandidates(cfg, targets, window, scr);
  if (const Candidate* best = FirstInView(cfg, input.scan, box, scr)) {
    out.cmd = best->twist;
    out.mode = Mode::kFollow;
    return finish();
  }
  Recover(cfg, window, box, test, origin_clearance, targets.local_goal,
          "no velocity in the window can stop within view of the scan", &out);
  return finish();
}

}  // namespace mirage::planning
