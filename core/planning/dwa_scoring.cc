#include "core/planning/dwa_scoring.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"

namespace mirage::planning::dwa_internal {

// Score terms, normalised over the admissible samples, then weighted; ranked best first.
void RankCandidates(const DwaConfig& cfg, const Targets& targets, const DynamicWindow& window,
                    Scratch& scr) {
  const std::vector<Candidate>& admissible = scr.admissible;
  const std::vector<Vec2>& path = targets.path;
  const Vec2 goal = targets.goal;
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
  const bool open_end = targets.path_last + 1 == path.size();
  for (size_t i = 0; i < n; ++i) {
    const Candidate& a = admissible[i];
    if (use_path) {
      goal_term[i] = a.goal_distance;
      path_term[i] = PathDistance(path, 0, targets.path_last, open_end,
                                  a.end.Transform({cfg.forward_point_distance, 0.0}));
    } else if (a.reaches_goal) {
      goal_term[i] = M_PI;
    } else {
      const Vec2 to_goal = goal - a.end.Position();
      goal_term[i] =
          M_PI - std::abs(geometry::NormalizeAngle(std::atan2(to_goal.y, to_goal.x) - a.end.yaw));
    }
    clearance_term[i] = a.clearance;
    velocity_term[i] = a.twist.v - std::min(0.0, window.v_min);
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
}

// The best sample whose stopping path lies in view of the scan (admissibility: it can stop in
// space known to be free); usually the first.
const Candidate* FirstInView(const DwaConfig& cfg, const Scan& scan, const Box& box,
                             const Scratch& scr) {
  const ViewTest view(scan, box);
  for (int i : scr.order) {
    const Candidate& a = scr.admissible[i];
    const int first = scr.offset[a.id], n_poses = scr.offset[a.id + 1] - first;
    const double t_stop = StopTime(cfg, a.twist.v, a.twist.w);
    const double step_t = std::max(cfg.sim_time, t_stop) / n_poses;
    bool in_view = true;
    for (int k = 0; in_view && k < n_poses && k * step_t < t_stop; ++k) {
      in_view = view.InView(scr.poses[first + k]);
    }
    if (in_view) return &a;
  }
  return nullptr;
}

// Recovery, when no sample is admissible.
void Recover(const DwaConfig& cfg, const DynamicWindow& window, const Box& box,
             const FootprintTest& test, double origin_clearance, Vec2 local_goal,
             absl::string_view why, PlanOutput* out) {
  const robot::Limits& lim = cfg.limits;
  const double v0 = window.v0, w0 = window.w0, dv = window.dv;
  out->mode = Mode::kRecovery;
  if (std::abs(v0) > dv) {
    // Still too fast to stop this period: brake at the limit along the current arc, which the
    // previous cycle's rollout cleared (commanding zero would let w drop faster than v and
    // leave the arc).
    const double v = std::clamp(v0 - std::copysign(dv, v0), window.v_min, window.v_max);
    out->cmd = {v, std::clamp(w0 * (v / v0), -lim.w_max, lim.w_max)};  // |v / v0| <= 1
    out->diagnostics.reason = absl::StrCat(why, "; braking along the arc");
    return;
  }
  // Stopped (or stopping this period): turn in place towards the local goal when the turn is
  // clear, else stay.
  const double angle = std::atan2(local_goal.y, local_goal.x);
  const double sign = angle >= 0.0 ? 1.0 : -1.0;
  const double sweep = std::clamp(std::abs(angle), 0.3, 0.5 * M_PI);
  const int n = static_cast<int>(std::ceil(sweep / 0.05));
  const double grow = SweepAllowance(box, 0.0, sweep / n);
  bool clear = grow < origin_clearance;
  for (int k = 1; k <= n && clear; ++k) {
    const double a = sign * sweep * k / n;
    double c;
    clear = test.Free(CentreAt(box, 0.0, 0.0, std::cos(a), std::sin(a)), grow, &c);
  }
  if (clear) {
    out->cmd = {0.0, sign * std::min(cfg.recovery_w, lim.w_max)};
    out->diagnostics.reason = absl::StrCat(why, "; turning towards the goal");
  } else {
    out->diagnostics.reason =
        absl::StrCat(why, " and turning towards the goal is blocked; stopping");
  }
}

}  // namespace mirage::planning::dwa_internal
