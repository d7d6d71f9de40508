#ifndef MIRAGE_CORE_PLANNING_DWA_ROLLOUTS_H_
#define MIRAGE_CORE_PLANNING_DWA_ROLLOUTS_H_

// The DWA planner's first stages (dwa_planner.cc only): the dynamic window and its velocity
// samples, the rollout poses of every sample, the obstacle set built from the scan, and the
// collision check that keeps the admissible samples.

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "core/planning/dwa_geometry.h"
#include "core/planning/dwa_planner.h"
#include "core/planning/planner.h"

namespace mirage::planning::dwa_internal {

// What this cycle heads for (robot frame): the path ahead, the goal within the planning reach,
// and the local goal (path[path_last], or the goal without a path).
struct Targets {
  std::vector<Vec2> path;
  Vec2 goal;
  size_t path_last = 0;
  Vec2 local_goal;
};

// The dynamic window: velocities reachable within one control period, inside the bounds, and
// its nv x nw sample grid (sample id = i * nw + j).
struct DynamicWindow {
  double v_min, v_max;  // the speed bounds this cycle (v_min <= v_max)
  double dv, dw;        // the window's reach: acceleration times the control period
  double v0, w0;        // the current velocity
  double v_lo, v_hi, w_lo, w_hi;
  int nv, nw;

  double SampleV(int i) const { return nv == 1 ? v_hi : v_lo + (v_hi - v_lo) * i / (nv - 1); }
  double SampleW(int j) const {
    return nw == 1 ? 0.5 * (w_lo + w_hi) : w_lo + (w_hi - w_lo) * j / (nw - 1);
  }
  robot::Twist Sample(int id) const { return {SampleV(id / nw), SampleW(id % nw)}; }
  int size() const { return nv * nw; }
};

// The window around the input's velocity, under the config's and the request's speed caps.
DynamicWindow MakeDynamicWindow(const DwaConfig& cfg, const PlanInput& input);

// Time to stop from (v, w): one period's latency plus braking at the acceleration limits.
inline double StopTime(const DwaConfig& cfg, double v, double w) {
  const robot::Limits& lim = cfg.limits;
  return cfg.control_period +
         std::max(std::abs(v) / (2.0 * lim.linear_accel), std::abs(w) / (2.0 * lim.angular_accel));
}

// How far a turning footprint sweeps outside its two end poses over one step.
inline double SweepAllowance(const Box& box, double step_travel, double step_turn) {
  const double major = std::max(box.half_length, box.half_width);
  return 0.5 * step_turn * major +
         0.125 * step_turn * (step_travel + box.bounding_radius * step_turn);
}

// The box spanned by the footprint centres of every rollout pose (and of the start pose).
struct Bounds {
  double x_min, x_max, y_min, y_max;
};

// Rolls every sample of 'window' forward: fills scr.offset, scr.inflate and scr.poses.
Bounds BuildRollouts(const DwaConfig& cfg, const DynamicWindow& window, const Box& box,
                     Scratch& scr);

// The lookup grid over 'bounds', with room for the footprint and the clearance cap around it.
ObstacleIndex MakeObstacleIndex(const DwaConfig& cfg, const Box& box, Bounds bounds, Scratch& scr);

// The scan's returns in the robot frame, gaps up to link_distance joined, into scr.points.
// 'beam_cos' / 'beam_sin': the layout's beam directions, or null to compute them.
void GatherReturns(const Scan& scan, const double* beam_cos, const double* beam_sin,
                   double link_distance, const ObstacleIndex& index, Scratch& scr);

// When the footprint at 'origin' already touches a return, shrinks *box by the penetration
// (and a millimetre) and returns the shrink; else nullopt.
std::optional<double> ShrinkIfSqueezed(const ObstacleIndex& index, const BoxPose& origin, Box* box);

// Clearance of the footprint at the start pose (0 when it touches a return).
double OriginClearance(const FootprintTest& test, const BoxPose& origin);

// The collision-free rollouts and what their scores need, into scr.admissible.
void CheckRollouts(const DwaConfig& cfg, const DynamicWindow& window, const Box& box,
                   const FootprintTest& test, double origin_clearance, const Targets& targets,
                   Scratch& scr);

}  // namespace mirage::planning::dwa_internal

#endif  // MIRAGE_CORE_PLANNING_DWA_ROLLOUTS_H_
