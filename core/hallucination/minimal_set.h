#ifndef MIRAGE_CORE_HALLUCINATION_MINIMAL_SET_H_
#define MIRAGE_CORE_HALLUCINATION_MINIMAL_SET_H_

#include <vector>

#include "absl/status/status.h"
#include "core/geometry/beam_fan.h"
#include "core/geometry/shapes.h"
#include "core/hallucination/plan_window.h"
#include "core/hallucination/swept_footprint.h"

namespace mirage::hallucination {

// The representative minimal obstacle set of HLSD (docs/hallucination.md has the reading).
// A triple is (c_c, c_m, c_g) on the plan; c_m' is the mirror of c_m across the chord c_c-c_g;
// a wall from the inner edge of the body at c_m to the robot's width short of c_m' blocks the
// chord, and the mirrored way round is exactly as long as the plan. For one chord, walls from
// every c_m between its ends (every triple_stride_m of path length) fill the lens between the
// plan and its mirror. Chords span windows of the plan of 2 * triple_half_span_m; with
// 'multiscale' also windows twice, four times ... as long, up to the whole plan (windows of
// one size overlap by half), so that no shortcut between any two configurations of the plan
// stays open. Where c_m is within straight_tolerance_m of the chord the plan is straight there
// and needs nothing; where c_m' is within the robot's width of c_m (smallest windows only) the
// wall degenerates to one obstacle point (a disc of point_radius_m) touching the inner side.
struct MinimalConfig {
  double triple_half_span_m = 0.25;
  double triple_stride_m = 0.05;
  double straight_tolerance_m = 0.005;
  double point_radius_m = 0.02;
  bool multiscale = true;

  absl::Status Validate() const;
};

// Walls and points in the robot frame at c_t, already clipped so that none touches the plan's
// swept footprint.
struct MinimalSet {
  std::vector<geometry::Segment> walls;
  std::vector<geometry::Circle> points;

  bool empty() const { return walls.empty() && points.empty(); }
};

// Builds the set for 'plan'. 'half_width' is the footprint's half width (with padding): the
// distance from the path to the inner edge of the body.
MinimalSet BuildMinimalSet(const Plan& plan, const SweptFootprint& swept, double half_width,
                           const MinimalConfig& config);

// Per beam, the distance to the first wall or point of the set; 'hits' must hold fan.beams()
// values and is lowered where a beam hits something nearer than the value it holds.
void CastMinimalSet(const geometry::BeamFan& fan, const MinimalSet& set, float* hits);

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_MINIMAL_SET_H_
