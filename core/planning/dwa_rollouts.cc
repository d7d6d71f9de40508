#include "core/planning/dwa_rollouts.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mirage::planning::dwa_internal {

// The dynamic window: velocities reachable within one control period, inside the bounds.
DynamicWindow MakeDynamicWindow(const DwaConfig& cfg, const PlanInput& input) {
  const robot::Limits& lim = cfg.limits;
  DynamicWindow win;
  win.v_max = std::min(cfg.max_speed, lim.v_max);
  win.v_min = std::max(cfg.min_speed, lim.v_min);
  if (input.max_speed > 0.0) {
    win.v_max = std::min(win.v_max, input.max_speed);
    win.v_min = std::max(win.v_min, -input.max_speed);
  }
  win.v_min = std::min(win.v_min, win.v_max);
  win.dv = lim.linear_accel * cfg.control_period;
  win.dw = lim.angular_accel * cfg.control_period;
  win.v0 = input.velocity.v;
  win.w0 = input.velocity.w;
  win.v_lo = std::clamp(win.v0 - win.dv, win.v_min, win.v_max);
  win.v_hi = std::clamp(win.v0 + win.dv, win.v_min, win.v_max);
  win.w_lo = std::clamp(win.w0 - win.dw, -lim.w_max, lim.w_max);
  win.w_hi = std::clamp(win.w0 + win.dw, -lim.w_max, lim.w_max);
  win.nv = cfg.v_samples;
  win.nw = cfg.w_samples;
  return win;
}

// Rollout poses. A rollout lasts sim_time, or longer when the robot needs longer to stop
// (StopTime), so that every kept command is admissible. Poses are sim_step apart, fewer when the
// footprint moves less than sim_granularity (translation, or corner travel when turning) per
// sim_step, and never more than half the footprint's length. Between two poses a turning
// footprint sweeps a little outside both (its ends swing sideways by up to half_length *
// dtheta / 2, plus the arc's sagitta), so each rollout's poses are checked with the footprint
// grown by that much (scr.inflate).
Bounds BuildRollouts(const DwaConfig& cfg, const DynamicWindow& window, const Box& box,
                     Scratch& scr) {
  const int n_samples = window.size();
  scr.offset.resize(n_samples + 1);
  scr.inflate.resize(n_samples);
  scr.offset[0] = 0;
  for (int id = 0; id < n_samples; ++id) {
    const double v = window.SampleV(id / window.nw), w = window.SampleW(id % window.nw);
    const double horizon = std::max(cfg.sim_time, StopTime(cfg, v, w));
    const double travel = std::max(std::abs(v), std::abs(w) * box.bounding_radius) * horizon;
    const int by_time = static_cast<int>(std::ceil(horizon / cfg.sim_step - 1e-9));
    const int by_travel = static_cast<int>(std::ceil(travel / cfg.sim_granularity - 1e-9));
    const int by_overlap = static_cast<int>(
        std::ceil(std::abs(v) * horizon / std::min(box.half_length, box.half_width)));
    const int n = std::clamp(std::max(std::min(by_time, by_travel), by_overlap), 1, kMaxSteps);
    scr.offset[id + 1] = scr.offset[id] + n;
    scr.inflate[id] = SweepAllowance(box, std::abs(v) * horizon / n, std::abs(w) * horizon / n);
  }
  scr.poses.resize(scr.offset[n_samples]);
  const BoxPose origin = CentreAt(box, 0.0, 0.0, 1.0, 0.0);
  Bounds b{std::min(origin.x, 0.0), std::max(origin.x, 0.0), 0.0, 0.0};
  for (int id = 0; id < n_samples; ++id) {
    const robot::Twist twist = window.Sample(id);
    const int n = scr.offset[id + 1] - scr.offset[id];
    const double horizon = std::max(cfg.sim_time, StopTime(cfg, twist.v, twist.w));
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
      b.x_min = std::min(b.x_min, poses[k].x);
      b.x_max = std::max(b.x_max, poses[k].x);
      b.y_min = std::min(b.y_min, poses[k].y);
      b.y_max = std::max(b.y_max, poses[k].y);
    }
  }
  return b;
}

// The lookup grid spans every footprint centre (and the footprint turning in place) with room
// for the footprint and the clearance cap around it.
ObstacleIndex MakeObstacleIndex(const DwaConfig& cfg, const Box& box, Bounds bounds, Scratch& scr) {
  const double reach = std::abs(box.offset) + box.bounding_radius;
  const double margin = reach + box.bounding_radius + cfg.clearance_cap + 2.0 * cfg.grid_resolution;
  const double x_min = std::min(bounds.x_min, -std::abs(box.offset)) - margin;
  const double x_max = std::max(bounds.x_max, std::abs(box.offset)) + margin;
  const double y_min = std::min(bounds.y_min, -std::abs(box.offset)) - margin;
  const double y_max = std::max(bounds.y_max, std::abs(box.offset)) + margin;
  return ObstacleIndex(scr, x_min, y_min, x_max, y_max, cfg.grid_resolution,
                       cfg.clearance_cap + box.circle_radius + 3.0 * cfg.grid_resolution * M_SQRT2);
}

// Returns into the robot frame (mount applied); no-return and invalid beams give none.
// Consecutive returns closer than link_distance are joined by points kLinkStep apart: beams
// grazing a surface return sparse points, between which a footprint corner could slip.
void GatherReturns(const Scan& scan, const double* beam_cos, const double* beam_sin,
                   double link_distance, const ObstacleIndex& index, Scratch& scr) {
  const geometry::LidarSpec& layout = scan.layout;
  const bool cached = beam_cos != nullptr && beam_sin != nullptr;
  if (!cached) {
    scr.beam_dir.resize(layout.beams);
    for (int i = 0; i < layout.beams; ++i) {
      scr.beam_dir[i] = {std::cos(layout.BeamAngle(i)), std::sin(layout.BeamAngle(i))};
    }
  }
  const double mc = std::cos(layout.mount.yaw), ms = std::sin(layout.mount.yaw);
  constexpr double kLinkStep = 0.02;
  scr.points.clear();
  bool have_prev = false;
  Vec2 prev;
  for (int i = 0; i < layout.beams; ++i) {
    const double r = scan.ranges[i];
    if (!(r >= layout.range_min && r <= layout.range_max)) {
      have_prev = false;
      continue;
    }
    const double bx = cached ? beam_cos[i] : scr.beam_dir[i].x;
    const double by = cached ? beam_sin[i] : scr.beam_dir[i].y;
    const double sx = r * bx, sy = r * by;
    const Vec2 p{layout.mount.x + mc * sx - ms * sy, layout.mount.y + ms * sx + mc * sy};
    if (have_prev) {
      const double gap = (p - prev).Norm();
      if (gap > kLinkStep && gap <= link_distance) {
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
}

// The footprint; when the padded one already touches a return (the robot is squeezed), it is
// shrunk by the penetration for this cycle, so that moves which keep or gain clearance remain.
std::optional<double> ShrinkIfSqueezed(const ObstacleIndex& index, const BoxPose& origin,
                                       Box* box) {
  const FootprintTest test(*box, index);
  const double depth = test.Penetration(origin);
  if (!(depth >= 0.0)) return std::nullopt;
  const double shrink = depth + 1e-3;
  const double min_half = 0.01;
  *box = MakeBox(std::max(min_half, box->half_length - shrink),
                 std::max(min_half, box->half_width - shrink), box->offset);
  return shrink;
}

// The sweep from the current pose to a rollout's first one must clear the returns too.
double OriginClearance(const FootprintTest& test, const BoxPose& origin) {
  double origin_clearance;
  if (!test.Free(origin, 0.0, &origin_clearance)) origin_clearance = 0.0;
  return origin_clearance;
}

// Check and measure every rollout. The goal terms use the pose at sim_time, except that a
// rollout passing within goal_tolerance of the goal scores as reaching it: overshooting the
// goal within the horizon is no reason to slow down.
void CheckRollouts(const DwaConfig& cfg, const DynamicWindow& window, const Box& box,
                   const FootprintTest& test, double origin_clearance, const Targets& targets,
                   Scratch& scr) {
  std::vector<Candidate>& admissible = scr.admissible;
  admissible.clear();
  const Vec2 goal = targets.goal;
  const double goal_tol2 = cfg.goal_tolerance * cfg.goal_tolerance;
  for (int id = 0; id < window.size(); ++id) {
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
    a.twist = window.Sample(id);
    a.end = robot::Integrate(geometry::Pose2{}, a.twist, cfg.sim_time);
    a.clearance = std::max(0.0, clearance);
    const Vec2 end = a.end.Position();
    const Vec2 end_point = a.end.Transform({cfg.forward_point_distance, 0.0});
    a.goal_distance = (end_point - targets.local_goal).Norm();
    a.reaches_goal = (end - goal).SquaredNorm() <= goal_tol2;
    const int n_poses = scr.offset[id + 1] - scr.offset[id];
    const double step_t = std::max(cfg.sim_time, StopTime(cfg, a.twist.v, a.twist.w)) / n_poses;
    for (int k = 0; !a.reaches_goal && k < n_poses && (k + 1) * step_t <= cfg.sim_time + 1e-9;
         ++k) {
      const BoxPose& p = scr.poses[scr.offset[id] + k];
      const Vec2 base{p.x - p.c * box.offset, p.y - p.s * box.offset};
      a.reaches_goal = a.reaches_goal || (base - goal).SquaredNorm() <= goal_tol2;
    }
    if (a.reaches_goal) a.goal_distance = 0.0;
    admissible.push_back(a);
  }
}

}  // namespace mirage::planning::dwa_internal
