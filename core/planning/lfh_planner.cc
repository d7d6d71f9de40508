#include "core/planning/lfh_planner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <unordered_map>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/common/rng.h"
#include "core/hallucination/hallucinator.h"
#include "core/hallucination/plan_window.h"
#include "core/planning/local_goal.h"
#include "core/planning/path_smoother.h"
#include "core/planning/planner_state.h"
#include "core/planning/scan_resampler.h"

namespace mirage::planning {
namespace {

constexpr double kPathSpacing = 0.05;  // m, the spacing the smoothing window is counted in

// Per-thread working memory of one LfhPlanner (Plan is const and may run on many threads).
struct LfhScratch {
  explicit LfhScratch(const LfhConfig& c)
      : hallucinator(c.hallucination), grid(c.local_grid), grid_planner(c.local_planner) {}
  hallucination::Hallucinator hallucinator;
  hallucination::HallucinatedScan scan;
  navigation::OccupancyGrid grid;
  navigation::GridPlanner grid_planner;
  nn::PredictorScratch predictor;
  std::vector<geometry::Pose2> poses;
};

LfhScratch& ScratchFor(uint64_t id, const LfhConfig& config) {
  thread_local std::unordered_map<uint64_t, std::unique_ptr<LfhScratch>> scratch;
  auto it = scratch.find(id);
  if (it == scratch.end()) {
    if (scratch.size() >= 16) scratch.clear();  // planners come and go (model reloads)
    it = scratch.emplace(id, std::make_unique<LfhScratch>(config)).first;
  }
  return *it->second;
}

std::atomic<uint64_t> next_id{1};

double MicrosSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

// The smoothed path that the corridor follows: from the robot, through the path ahead.
std::vector<geometry::Vec2> CorridorPath(const std::vector<geometry::Vec2>& ahead,
                                         const LfhConfig& config) {
  std::vector<geometry::Vec2> pts{{0.0, 0.0}};
  for (const geometry::Vec2& p : ahead) {
    if (p.Norm() > 0.5 * kPathSpacing) pts.push_back(p);
  }
  // Only the first metres are used (the local goal, the turn look-ahead, the corridor); the
  // smoothing window's length beyond them keeps their smoothed points exactly what the whole
  // path gives. The cap bounds the work: a goal or path point kilometres away (finite, so
  // valid) would otherwise be resampled into millions of points.
  const double used = std::max({config.local_goal_distance, config.turn_lookahead,
                                config.hallucination.plan.horizon_length_m});
  pts = ResamplePath(pts, kPathSpacing, used + (config.smoothing_window + 2) * kPathSpacing + 1.0);
  if (config.smoothing_window > 0) {
    pts = SavitzkyGolay(pts, config.smoothing_window, config.smoothing_order);
    pts.front() = {0.0, 0.0};
  }
  return pts;
}

// Poses along 'path' up to 'length' metres: the robot's own pose first, then the path's
// tangent directions.
void CorridorPoses(const std::vector<geometry::Vec2>& path, double length,
                   std::vector<geometry::Pose2>* poses) {
  poses->assign(1, geometry::Pose2{});
  double s = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const geometry::Vec2 d = path[i] - path[i - 1];
    s += d.Norm();
    if (s > length) break;
    const geometry::Vec2 next = i + 1 < path.size() ? path[i + 1] - path[i] : d;
    const geometry::Vec2 t = d + next;
    poses->push_back({path[i].x, path[i].y, std::atan2(t.y, t.x)});
  }
}

// Step 1, the path ahead: the request's, else planned on a grid from this scan (setting
// *planned), else straight to the goal.
std::vector<geometry::Vec2> PathToFollow(const LfhConfig& config, const PlanInput& input,
                                         geometry::Vec2 goal, LfhScratch& scratch, bool* planned) {
  std::vector<geometry::Vec2> ahead = PathAhead(input.global_path);
  if (ahead.empty() && config.plan_locally) {
    scratch.grid.Clear();
    scratch.grid.Recentre({0.0, 0.0});
    scratch.grid.Integrate(geometry::Pose2{}, input.scan.layout, input.scan.ranges.data());
    absl::StatusOr<std::vector<geometry::Vec2>> path =
        scratch.grid_planner.Plan(scratch.grid, {0.0, 0.0}, goal);
    if (path.ok()) {
      ahead = *std::move(path);
      *planned = true;
    }
  }
  if (ahead.empty()) ahead = {{0.0, 0.0}, goal};
  return ahead;
}

// Steps 2-3, the network's command: its scan is the corridor along 'path' hallucinated as most
// constrained (or the real scan resampled, with hallucination off).
robot::Twist NetworkCommand(const nn::Model& model, const nn::PredictorWeights& weights,
                            const LfhConfig& config, const PlanInput& input,
                            const std::vector<geometry::Vec2>& path, geometry::Vec2 local_goal,
                            LfhScratch& scratch) {
  if (config.hallucinate) {
    CorridorPoses(path, config.hallucination.plan.horizon_length_m, &scratch.poses);
    const hallucination::Plan plan =
        hallucination::PlanFromPoses(scratch.poses, config.hallucination.plan);
    scratch.hallucinator.MostConstrained(plan, &scratch.scan);
    return weights.Predict(scratch.scan.exits.exit.data(), local_goal, input.velocity,
                           &scratch.predictor);
  }
  thread_local std::vector<float> ranges;
  ranges.assign(model.encoding.lidar.beams, static_cast<float>(model.encoding.lidar.range_max));
  ScanResampler(model.encoding.lidar).Resample(input.scan, ranges.data());
  return weights.Predict(ranges.data(), local_goal, input.velocity, &scratch.predictor);
}

// Step 4: turns in place while the path direction ('error', rad) is far off the heading, with
// hysteresis kept in the state; true while turning.
bool UpdateTurning(const LfhConfig& config, double error, PlannerState* state) {
  if (config.turn_in_place) {
    if (state->turning && std::abs(error) < config.turn_exit) state->turning = false;
    if (!state->turning && std::abs(error) > config.turn_enter) state->turning = true;
  }
  return config.turn_in_place && state->turning;
}

// Steps 5-6: speed modulation of 'policy' against the real scan, and recovery; sets out's
// command, and its mode, reason and collision probability when they change.
void ModulateSpeed(const LfhConfig& config, const PlanInput& input, const robot::Twist& policy,
                   geometry::Vec2 local_goal, PlannerState* state, PlanOutput* out) {
  const SafetyCheck check(config.check, input.scan);
  if (config.recovery_enabled) {
    GuardedCommand g = Guard(check, config.recovery, policy, local_goal, state);
    out->cmd = g.cmd;
    out->diagnostics.collision_probability = g.collision_probability;
    if (g.mode != Mode::kFollow) {
      out->mode = g.mode;
      out->diagnostics.reason = std::move(g.reason);
    }
    return;
  }
  double p = 0.0;
  robot::Twist cmd = policy;
  const bool safe = check.MakeSafe(&cmd, &p, common::Rng::DeriveSeed(0x5AFE, state->cycle));
  out->cmd = safe ? cmd : robot::Twist{};
  out->diagnostics.collision_probability = p;
  if (!safe || cmd.v < policy.v - 1e-9) {
    out->mode = Mode::kSlowDown;
    out->diagnostics.reason =
        safe ? "slowed by the collision check" : "no safe command (recovery off): stopped";
  }
}

}  // namespace

absl::Status LfhConfig::Validate() const {
  if (absl::Status s = local_grid.Validate(); !s.ok()) return s;
  if (absl::Status s = local_planner.Validate(); !s.ok()) return s;
  if (smoothing_window < 0 || smoothing_window > 999 ||
      (smoothing_window > 0 &&
       (smoothing_window % 2 == 0 || smoothing_order < 0 || smoothing_order >= smoothing_window))) {
    return absl::InvalidArgumentError(
        "lfh smoothing_window must be 0 (off) or odd and larger than smoothing_order");
  }
  if (!(local_goal_distance > 0.0 && std::isfinite(local_goal_distance))) {
    return absl::InvalidArgumentError("lfh local_goal_distance must be positive (m)");
  }
  if (absl::Status s = hallucination.Validate(); !s.ok()) return s;
  if (!(turn_exit >= 0.0 && turn_exit < turn_enter && turn_enter <= M_PI)) {
    return absl::InvalidArgumentError("lfh turn thresholds need 0 <= turn_exit < turn_enter <= pi");
  }
  if (!(turn_lookahead > 0.0 && turn_gain > 0.0 && turn_speed > 0.0 &&
        std::isfinite(turn_lookahead + turn_gain + turn_speed))) {
    return absl::InvalidArgumentError("lfh turn_lookahead, turn_gain and turn_speed must be > 0");
  }
  if (!(speed_scale > 0.0 && max_speed > 0.0 && std::isfinite(speed_scale + max_speed))) {
    return absl::InvalidArgumentError("lfh speed_scale and max_speed must be positive");
  }
  if (!(goal_tolerance >= 0.0 && std::isfinite(goal_tolerance))) {
    return absl::InvalidArgumentError("lfh goal_tolerance must be >= 0 (m)");
  }
  if (absl::Status s = check.Validate(); !s.ok()) return s;
  return recovery.Validate();
}

LfhPlanner::LfhPlanner(std::shared_ptr<const nn::Model> model, const LfhConfig& config)
    : model_(std::move(model)),
      weights_(*model_),
      config_(config),
      id_(next_id++),
      state_owner_(StateKind::kLfh, model_->name) {
  config_.hallucination.technique = data::Technique::kMostConstrained;
  config_.hallucination.lidar = model_->encoding.lidar;
  info_.name = model_->name;
  info_.kind = "lfh";
  info_.version = nn::ModelVersion(*model_);
  info_.lidar = model_->encoding.lidar;
  info_.safety = config.speed_modulation;
}

// One cycle: the path ahead and the local goal, the network's command on the hallucinated
// corridor, capped, turning in place when far off the path, then speed modulation.
absl::StatusOr<PlanOutput> LfhPlanner::Plan(const PlanInput& input) const {
  const auto start = std::chrono::steady_clock::now();
  if (absl::Status s = ValidatePlanInput(input); !s.ok()) return s;
  absl::StatusOr<PlannerState> state = DecodeState(input.state, state_owner_);
  if (!state.ok()) return state.status();
  ++state->cycle;
  PlanOutput out;
  LfhScratch& scratch = ScratchFor(id_, config_);

  const geometry::Vec2 goal = WithinReach(input.goal);
  const std::vector<geometry::Vec2> path = CorridorPath(
      PathToFollow(config_, input, goal, scratch, &out.diagnostics.planned_path), config_);
  const geometry::Vec2 local_goal = LocalGoalDirection(path, goal, config_.local_goal_distance);
  out.diagnostics.local_goal = local_goal;
  if (goal.Norm() <= config_.goal_tolerance) {
    out.mode = Mode::kGoalReached;
    out.diagnostics.reason = "within the goal tolerance";
    const uint32_t cycle = state->cycle;
    *state = PlannerState{};
    state->cycle = cycle;
    out.state = EncodeState(*state, state_owner_);
    out.diagnostics.compute_us = MicrosSince(start);
    return out;
  }

  robot::Twist policy =
      NetworkCommand(*model_, weights_, config_, input, path, local_goal, scratch);
  if (absl::Status s = CheckNetworkOutput(policy, model_->name); !s.ok()) return s;
  double cap = config_.max_speed;
  if (input.max_speed > 0.0) cap = std::min(cap, input.max_speed);
  policy.v = std::clamp(policy.v * config_.speed_scale, -cap, cap);

  const geometry::Vec2 dir = LocalGoalDirection(path, goal, config_.turn_lookahead);
  const double error = std::atan2(dir.y, dir.x);
  const bool turning = UpdateTurning(config_, error, &*state);
  if (turning) {
    policy = {0.0, std::clamp(config_.turn_gain * error, -config_.turn_speed, config_.turn_speed)};
  }
  out.cmd = policy;
  out.mode = turning ? Mode::kTurnInPlace : Mode::kFollow;
  if (turning)
    out.diagnostics.reason = absl::StrFormat("path %.0f deg off the heading", error * 180.0 / M_PI);
  if (config_.speed_modulation) ModulateSpeed(config_, input, policy, local_goal, &*state, &out);
  out.state = EncodeState(*state, state_owner_);
  out.diagnostics.compute_us = MicrosSince(start);
  return out;
}

}  // namespace mirage::planning
