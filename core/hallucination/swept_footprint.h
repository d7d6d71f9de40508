#ifndef MIRAGE_CORE_HALLUCINATION_SWEPT_FOOTPRINT_H_
#define MIRAGE_CORE_HALLUCINATION_SWEPT_FOOTPRINT_H_

#include <vector>

#include "core/geometry/beam_fan.h"
#include "core/geometry/footprint.h"
#include "core/geometry/shapes.h"
#include "core/hallucination/plan_window.h"

namespace mirage::hallucination {

// The union of the robot footprint placed at every pose of a plan (robot frame at c_t).
// It is C*_free of the most constrained hallucination (LfH): everything outside is obstacle.
// It is also the region no hallucinated obstacle of either technique may touch.
class SweptFootprint {
 public:
  SweptFootprint() = default;
  SweptFootprint(const geometry::Footprint& footprint, const Plan& plan) { Reset(footprint, plan); }
  // Rebuilds for a new plan, reusing memory.
  void Reset(const geometry::Footprint& footprint, const Plan& plan);

  const std::vector<geometry::OrientedBox>& boxes() const { return boxes_; }
  // True when 'p' is inside the union, or within 'tolerance' metres of it.
  bool Contains(geometry::Vec2 p, double tolerance = 0.0) const;
  // Distance from 'p' to the union (0 inside).
  double Distance(geometry::Vec2 p) const;
  // True when no part of the union is closer than 'clearance' to 'p' (faster than Distance).
  bool IsClear(geometry::Vec2 p, double clearance) const;

 private:
  std::vector<geometry::OrientedBox> boxes_;
};

// Per-beam ranges where each beam leaves the swept footprint, and where it next comes back.
struct BeamExits {
  std::vector<float> exit;     // first exit from the union, capped at range_max (LfH range)
  std::vector<float> reentry;  // next entry into the union after 'exit', or range_max
};

// Casts every beam of a LiDAR from its mount (robot frame) against a swept footprint, exactly:
// each footprint box gives each beam a closed interval, and the exit is the end of the
// connected run of intervals that contains the sensor. The continuous sweep between two
// successive placements is their convex hull (to within the sagitta of the small turn between
// them), so a beam that crosses both also covers the gap between their intervals; this closes
// the notches that discrete placements leave at the outer edge of a turn. Holds scratch memory;
// reuse one instance per thread.
class SweptFootprintCaster {
 public:
  explicit SweptFootprintCaster(const geometry::LidarSpec& lidar);
  const geometry::BeamFan& fan() const { return fan_; }

  void Cast(const SweptFootprint& swept, BeamExits* out);

 private:
  struct Pending {
    int beam;
    float t_in;
    float t_out;
  };
  // Cast's first stage: the per-beam scratch reset for n beams.
  void ResetScratch(int n);
  // Cast's last stage: the pending intervals, sorted per beam, extend the reach or give the
  // re-entry; writes the exits and re-entries.
  void ResolvePending(float range_max, BeamExits* out);
  geometry::BeamFan fan_;
  std::vector<float> reach_;
  std::vector<Pending> pending_, sorted_;
  std::vector<int> bucket_start_, fill_;
  // Per beam: the last box that the beam crossed, and that crossing's interval.
  std::vector<int> last_box_, last_pending_;
  std::vector<float> last_in_, last_out_;
  // Beam directions as floats, and per-box scratch intervals, for the vectorised slab loop.
  std::vector<float> beam_x_, beam_y_, t_in_, t_out_;
};

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_SWEPT_FOOTPRINT_H_
