#include "core/planning/dwa_planner.h"

#include "core/planning/dwa_geometry.h"
#include "core/planning/local_goal.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace mirage::planning {

using dwa_internal::Box;
using dwa_internal::BoxPose;
using dwa_internal::Candidate;
using dwa_internal::CentreAt;
using dwa_internal::Cluster;
using dwa_internal::FiniteNonNegative;
using dwa_internal::FinitePositive;
using dwa_internal::FootprintTest;
using dwa_internal::kClusterRadius;
using dwa_internal::kMaxCells;
using dwa_internal::kMaxSamplesPerAxis;
using dwa_internal::kMaxSteps;
using dwa_internal::MakeBox;
using dwa_internal::Normalize;
using dwa_internal::ObstacleIndex;
using dwa_internal::PathDistance;
using dwa_internal::Scratch;
using dwa_internal::ViewTest;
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

absl::StatusOr<PlanOutput> DwaPlanner::Plan(const PlanInput& input) const {
  const auto t_start = std::chrono::steady_clock::now();
  if (absl::Status s = ValidatePlanInput(input); !s.ok()) return s;
  if (!input.state.empty()) {
    return absl::InvalidArgumentError(
        "dwa keeps no state between cycles, but the request carries state bytes");
  }
  const DwaConfig& cfg = config_;
  PlanOutput out;
  auto finish = [&]() -> PlanOutput {
    out.diagnostics.compute_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_start)
            .count();
    return std::move(out);
  };

  // The local goal, as the other planners pick it (local_goal.h): the first point of the path
  // ahead farther than local_goal_distance, the path's end when none is, or the goal without
  // a path. Both within the planning reach: a far goal is a direction.
  const std::vector<Vec2> path = PathAhead(input.global_path);
  const Vec2 goal = WithinReach(input.goal);
  const size_t path_last = LocalGoalIndex(path, cfg.local_goal_distance);
  const Vec2 local_goal = path.empty() ? goal : path[path_last];
  const double lg_norm = local_goal.Norm();
  out.diagnostics.local_goal = lg_norm > 1e-9 ? local_goal * (1.0 / lg_norm) : Vec2{1.0, 0.0};

  if (goal.Norm() <= cfg.goal_tolerance) {
    out.mode = Mode::kGoalReached;
    out.diagnostics.reason = "within goal_tolerance of the goal";
    return finish();
  }

  // The dynamic window: velocities reachable within one control period, inside the bounds.
  const robot::Limits& lim = cfg.limits;
  double v_max = std::min(cfg.max_speed, lim.v_max);
  double v_min = std::max(cfg.min_speed, lim.v_min);
  if (input.max_speed > 0.0) {
    v_max = std::min(v_max, input.max_speed);
    v_min = std::max(v_min, -input.max_speed);
  }
  v_min = std::min(v_min, v_max);
  const double dv = lim.linear_accel * cfg.control_period;
  const double dw = lim.angular_accel * cfg.control_period;
  const double v0 = input.velocity.v, w0 = input.velocity.w;
  const double v_lo = std::clamp(v0 - dv, v_min, v_max), v_hi = std::clamp(v0 + dv, v_min, v_max);
  const double w_lo = std::clamp(w0 - dw, -lim.w_max, lim.w_max);
  const double w_hi = std::clamp(w0 + dw, -lim.w_max, lim.w_max);
  const int nv = cfg.v_samples, nw = cfg.w_samples;
  auto sample_v = [&](int i) { return nv == 1 ? v_hi : v_lo + (v_hi - v_lo) * i / (nv - 1); };
  auto sample_w = [&](int j) {
    return nw == 1 ? 0.5 * (w_lo + w_hi) : w_lo + (w_hi - w_lo) * j / (nw - 1);
  };

  // The footprint; when the padded one already touches a return (the robot is squeezed), it is
  // shrunk by the penetration for this cycle, so that moves which keep or gain clearance remain.
  Box box =
      MakeBox(cfg.footprint.HalfLength(), cfg.footprint.HalfWidth(), cfg.footprint.centre_offset_x);

  // Rollout poses. A rollout lasts sim_time, or longer when the robot needs longer to stop
  // (one period's latency plus braking at the limits), so that every kept command is
  // admissible. Poses are sim_step apart, fewer when the footprint moves less than
  // sim_granularity (translation, or corner travel when turning) per sim_step, and never more
  // than half the footprint's length. Between two poses a turning footprint sweeps a little
  // outside both (its ends swing sideways by up to half_length * dtheta / 2, plus the arc's
  // sagitta), so each rollout's poses are checked with the footprint grown by that much.
  auto stop_time = [&](double v, double w) {
    return cfg.control_period + std::max(std::abs(v) / (2.0 * lim.linear_accel),
                                         std::abs(w) / (2.0 * lim.angular_accel));
  };
  auto sweep_allowance = [&](double step_travel, double step_turn) {
    const double major = std::max(box.half_length, box.half_width);
    return 0.5 * step_turn * major +
           0.125 * step_turn * (step_travel + box.bounding_radius * step_turn);
  };
  Scratch& scr = []() -> Scratch& {
    thread_local Scratch scratch;
    return scratch;
  }();
  const int n_samples = nv * nw;
  scr.offset.resize(n_samples + 1);
  scr.inflate.resize(n_samples);
  scr.offset[0] = 0;
  for (int id = 0; id < n_samples; ++id) {
    const double v = sample_v(id / nw), w = sample_w(id % nw);
    const double horizon = std::max(cfg.sim_time, stop_time(v, w));
    const double travel = std::max(std::abs(v), std::abs(w) * box.bounding_radius) * horizon;
    const int by_time = static_cast<int>(std::ceil(horizon / cfg.sim_step - 1e-9));
    const int by_travel = static_cast<int>(std::ceil(travel / cfg.sim_granularity - 1e-9));
    const int by_overlap = static_cast<int>(
        std::ceil(std::abs(v) * horizon / std::min(box.half_length, box.half_width)));
    const int n = std::clamp(std::max(std::min(by_time, by_travel), by_overlap), 1, kMaxSteps);
    scr.offset[id + 1] = scr.offset[id] + n;
    scr.inflate[id] = sweep_allowance(std::abs(v) * horizon / n, std::abs(w) * horizon / n);
  }
  scr.poses.resize(scr.offset[n_samples]);
  const BoxPose origin = CentreAt(box, 0.0, 0.0, 1.0, 0.0);
  double x_min = std::min(origin.x, 0.0), x_max = std::max(origin.x, 0.0);
  double y_min = 0.0, y_max = 0.0;
  for (int id = 0; id < n_samples; ++id) {
    const robot::Twist twist{sample_v(id / nw), sample_w(id % nw)};
    const int n = scr.offset[id + 1] - scr.offset[id];
    const double horizon = std::max(cfg.sim_time, stop_time(twist.v, twist.w));
    // Each step is the same exact arc, composed onto the previous pose.
    const geometry::Pose2 step = robot::Integrate(geometry::Pose2{}, twist, horizon / n);
    const double ct = std::cos(step.yaw), st = std::sin(step.yaw);
    BoxPose* poses = scr.poses.data() + scr.offset[id];
    double x = 0.0, y = 0.0, c = 1.0, s = 0.0;
    for (int k = 0; k < n; ++k) {
      x += c * step.x - s * step.y;
      y += s * step.x + c * step.y;
      const double cn = c * ct - s * st;
      s = s * ct + c * st;
      c = cn;
      poses[k] = CentreAt(box, x, y, c, s);
      x_min = std::min(x_min, poses[k].x);
      x_max = std::max(x_max, poses[k].x);
      y_min = std::min(y_min, poses[k].y);
      y_max = std::max(y_max, poses[k].y);
    }
  }

  // The lookup grid spans every footprint centre (and the footprint turning in place) with
  // room for the footprint and the clearance cap around it.
  const double reach = std::abs(box.offset) + box.bounding_radius;
  const double margin = reach + box.bounding_radius + cfg.clearance_cap + 2.0 * cfg.grid_resolution;
  x_min = std::min(x_min, -std::abs(box.offset)) - margin;
  x_max = std::max(x_max, std::abs(box.offset)) + margin;
  y_min = std::min(y_min, -std::abs(box.offset)) - margin;
  y_max = std::max(y_max, std::abs(box.offset)) + margin;
  ObstacleIndex index(scr, x_min, y_min, x_max, y_max, cfg.grid_resolution,
                      cfg.clearance_cap + box.circle_radius + 3.0 * cfg.grid_resolution * M_SQRT2);

  // Returns into the robot frame (mount applied); no-return and invalid beams give none.
  const geometry::LidarSpec& layout = input.scan.layout;
  const bool cached = layout.beams == info_.lidar.beams &&
                      layout.angle_min == info_.lidar.angle_min &&
                      layout.angle_increment == info_.lidar.angle_increment &&
                      static_cast<int>(beam_cos_.size()) == layout.beams;
  if (!cached) {
    scr.beam_dir.resize(layout.beams);
    for (int i = 0; i < layout.beams; ++i) {
      scr.beam_dir[i] = {std::cos(layout.BeamAngle(i)), std::sin(layout.BeamAngle(i))};
    }
  }
  const double mc = std::cos(layout.mount.yaw), ms = std::sin(layout.mount.yaw);
  // Consecutive returns closer than link_distance are joined by points kLinkStep apart: beams
  // grazing a surface return sparse points, between which a footprint corner could slip.
  constexpr double kLinkStep = 0.02;
  scr.points.clear();
  bool have_prev = false;
  Vec2 prev;
  for (int i = 0; i < layout.beams; ++i) {
    const double r = input.scan.ranges[i];
    if (!(r >= layout.range_min && r <= layout.range_max)) {
      have_prev = false;
      continue;
    }
    const double bx = cached ? beam_cos_[i] : scr.beam_dir[i].x;
    const double by = cached ? beam_sin_[i] : scr.beam_dir[i].y;
    const double sx = r * bx, sy = r * by;
    const Vec2 p{layout.mount.x + mc * sx - ms * sy, layout.mount.y + ms * sx + mc * sy};
    if (have_prev) {
      const double gap = (p - prev).Norm();
      if (gap > kLinkStep && gap <= cfg.link_distance) {
        const int n = static_cast<int>(std::ceil(gap / kLinkStep));
        for (int k = 1; k < n; ++k) {
          const Vec2 q = prev + (p - prev) * (static_cast<double>(k) / n);
          if (index.Inside(q)) scr.points.push_back(q);
        }
      }
    }
    if (index.Inside(p)) scr.points.push_back(p);
    prev = p;
    have_prev = true;
  }
  index.Build();

  {
    const FootprintTest test(box, index);
    const double depth = test.Penetration(origin);
    if (depth >= 0.0) {
      const double shrink = depth + 1e-3;
      const double min_half = 0.01;
      box = MakeBox(std::max(min_half, box.half_length - shrink),
                    std::max(min_half, box.half_width - shrink), box.offset);
      out.diagnostics.reason =
          absl::StrFormat("footprint touches the scan; shrunk by %.3f m this cycle", shrink);
    }
  }
  const FootprintTest test(box, index);

  // Check and measure every rollout. The goal terms use the pose at sim_time, except that a
  // rollout passing within goal_tolerance of the goal scores as reaching it: overshooting the
  // goal within the horizon is no reason to slow down.
  std::vector<Candidate>& admissible = scr.admissible;
  admissible.clear();
  // The sweep from the current pose to a rollout's first one must clear the returns too.
  double origin_clearance;
  if (!test.Free(origin, 0.0, &origin_clearance)) origin_clearance = 0.0;
  const double goal_tol2 = cfg.goal_tolerance * cfg.goal_tolerance;
  for (int id = 0; id < n_samples; ++id) {
    double clearance = cfg.clearance_cap;
    bool ok = scr.inflate[id] < origin_clearance;
    for (int k = scr.offset[id]; ok && k < scr.offset[id + 1]; ++k) {
      double c;
      if (!test.Free(scr.poses[k], scr.inflate[id], &c)) {
        ok = false;
        break;
      }
      clearance = std::min(clearance, c);
    }
    if (!ok) continue;
    Candidate a;
    a.id = id;
    a.twist = {sample_v(id / nw), sample_w(id % nw)};
    a.end = robot::Integrate(geometry::Pose2{}, a.twist, cfg.sim_time);
    a.clearance = std::max(0.0, clearance);
    const Vec2 end = a.end.Position();
    const Vec2 end_point = a.end.Transform({cfg.forward_point_distance, 0.0});
    a.goal_distance = (end_point - local_goal).Norm();
    a.reaches_goal = (end - goal).SquaredNorm() <= goal_tol2;
    const int n_poses = scr.offset[id + 1] - scr.offset[id];
    const double step_t = std::max(cfg.sim_time, stop_time(a.twist.v, a.twist.w)) / n_poses;
    for (int k = 0; !a.reaches_goal && k < n_poses && (k + 1) * step_t <= cfg.sim_time + 1e-9;
         ++k) {
      const BoxPose& p = scr.poses[scr.offset[id] + k];
      const Vec2 base{p.x - p.c * box.offset, p.y - p.s * box.offset};
      a.reaches_goal = a.reaches_goal || (base - goal).SquaredNorm() <= goal_tol2;
    }
    if (a.reaches_goal) a.goal_distance = 0.0;
    admissible.push_back(a);
  }

  // Recovery, when no sample is admissible.
  auto recover = [&](absl::string_view why) -> PlanOutput {
    out.mode = Mode::kRecovery;
    if (std::abs(v0) > dv) {
      // Still too fast to stop this period: brake at the limit along the current arc, which
      // the previous cycle's rollout cleared (commanding zero would let w drop faster than v
      // and leave the arc).
      const double v = std::clamp(v0 - std::copysign(dv, v0), v_min, v_max);
      out.cmd = {v, std::clamp(w0 * (v / v0), -lim.w_max, lim.w_max)};  // |v / v0| <= 1
      out.diagnostics.reason = absl::StrCat(why, "; braking along the arc");
      return finish();
    }
    // Stopped (or stopping this period): turn in place towards the local goal when the turn
    // is clear, else stay.
    const double angle = std::atan2(local_goal.y, local_goal.x);
    const double sign = angle >= 0.0 ? 1.0 : -1.0;
    const double sweep = std::clamp(std::abs(angle), 0.3, 0.5 * M_PI);
    const int n = static_cast<int>(std::ceil(sweep / 0.05));
    const double grow = sweep_allowance(0.0, sweep / n);
    bool clear = grow < origin_clearance;
    for (int k = 1; k <= n && clear; ++k) {
      const double a = sign * sweep * k / n;
      double c;
      clear = test.Free(CentreAt(box, 0.0, 0.0, std::cos(a), std::sin(a)), grow, &c);
    }
    if (clear) {
      out.cmd = {0.0, sign * std::min(cfg.recovery_w, lim.w_max)};
      out.diagnostics.reason = absl::StrCat(why, "; turning towards the goal");
    } else {
      out.diagnostics.reason =
          absl::StrCat(why, " and turning towards the goal is blocked; stopping");
    }
    return finish();
  };
  if (admissible.empty()) return recover("no collision-free velocity in the window");

  // Score terms, normalised over the admissible samples, then weighted.
  const size_t n = admissible.size();
  std::vector<double>& goal_term = scr.goal_term;
  std::vector<double>& path_term = scr.path_term;
  std::vector<double>& clearance_term = scr.clearance_term;
  std::vector<double>& velocity_term = scr.velocity_term;
  goal_term.resize(n);
  path_term.resize(n);
  clearance_term.resize(n);
  velocity_term.resize(n);
  const bool use_path = !path.empty();
  const bool open_end = path_last + 1 == path.size();
  for (size_t i = 0; i < n; ++i) {
    const Candidate& a = admissible[i];
    if (use_path) {
      goal_term[i] = a.goal_distance;
      path_term[i] = PathDistance(path, 0, path_last, open_end,
                                  a.end.Transform({cfg.forward_point_distance, 0.0}));
    } else if (a.reaches_goal) {
      goal_term[i] = M_PI;
    } else {
      const Vec2 to_goal = goal - a.end.Position();
      goal_term[i] =
          M_PI - std::abs(geometry::NormalizeAngle(std::atan2(to_goal.y, to_goal.x) - a.end.yaw));
    }
    clearance_term[i] = a.clearance;
    velocity_term[i] = a.twist.v - std::min(0.0, v_min);
  }
  Normalize(cfg.normalization, /*benefit=*/!use_path, &goal_term);
  if (use_path) Normalize(cfg.normalization, /*benefit=*/false, &path_term);
  Normalize(cfg.normalization, /*benefit=*/true, &clearance_term);
  Normalize(cfg.normalization, /*benefit=*/true, &velocity_term);
  std::vector<double>& score = scr.score;
  std::vector<int>& order = scr.order;
  score.resize(n);
  order.resize(n);
  for (size_t i = 0; i < n; ++i) {
    score[i] = cfg.heading_weight * goal_term[i] +
               (use_path ? cfg.path_weight * path_term[i] : 0.0) +
               cfg.clearance_weight * clearance_term[i] + cfg.velocity_weight * velocity_term[i];
    order[i] = static_cast<int>(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[a] > score[b]; });

  // The best sample whose stopping path lies in view of the scan (admissibility: it can stop
  // in space known to be free); usually the first.
  const ViewTest view(input.scan, box);
  for (int i : order) {
    const Candidate& a = admissible[i];
    const int first = scr.offset[a.id], n_poses = scr.offset[a.id + 1] - first;
    const double t_stop = stop_time(a.twist.v, a.twist.w);
    const double step_t = std::max(cfg.sim_time, t_stop) / n_poses;
    bool in_view = true;
    for (int k = 0; in_view && k < n_poses && k * step_t < t_stop; ++k) {
      in_view = view.InView(scr.poses[first + k]);
    }
    if (!in_view) continue;
    out.cmd = a.twist;
    out.mode = Mode::kFollow;
    return finish();
  }
  return recover("no velocity in the window can stop within view of the scan");
}

}  // namespace mirage::planning
