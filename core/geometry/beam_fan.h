#ifndef MIRAGE_CORE_GEOMETRY_BEAM_FAN_H_
#define MIRAGE_CORE_GEOMETRY_BEAM_FAN_H_

#include <vector>

#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"
#include "core/geometry/ray_cast.h"
#include "core/geometry/shapes.h"

namespace mirage::geometry {

// A LiDAR's beams as rays in the robot frame: the sensor origin (the mount position) and each
// beam's unit direction, precomputed once per layout so casting needs no trigonometry.
class BeamFan {
 public:
  explicit BeamFan(const LidarSpec& spec);

  int beams() const { return spec_.beams; }
  const LidarSpec& spec() const { return spec_; }
  Vec2 origin() const { return spec_.mount.Position(); }
  Ray BeamRay(int i) const { return {origin(), {cos_[i], sin_[i]}}; }
  const double* cos() const { return cos_.data(); }
  const double* sin() const { return sin_.data(); }

  // Calls f(first, last) for each run of beams whose robot-frame angle lies in [lo, hi]
  // (radians, hi - lo < 2 pi, either may lie outside (-pi, pi]); at most two runs.
  template <typename F>
  void ForBeamsInSector(double lo, double hi, F&& f) const;

  // Sector [*lo, *hi] (robot-frame angles) that 'box' subtends seen from the origin; false
  // when the origin is inside the box (then every beam may hit it).
  bool BoxSector(const OrientedBox& box, double* lo, double* hi) const;
  // Sector that the segment subtends; false when the segment passes through the origin.
  bool SegmentSector(const Segment& s, double* lo, double* hi) const;
  // Sector that the circle subtends; false when the origin is inside it.
  bool CircleSector(const Circle& c, double* lo, double* hi) const;

 private:
  LidarSpec spec_;
  double angle0_;  // robot-frame angle of beam 0
  std::vector<double> cos_, sin_;
};

template <typename F>
void BeamFan::ForBeamsInSector(double lo, double hi, F&& f) const {
  const int n = spec_.beams;
  const double inc = spec_.angle_increment;
  // Shift the sector so it starts within one turn after beam 0; then it can overlap the fan
  // (at most 2 pi wide) only as itself or one turn earlier or later.
  const double shift = 2.0 * M_PI * std::floor((lo - angle0_) / (2.0 * M_PI));
  lo -= shift;
  hi -= shift;
  for (int k = -1; k <= 1; ++k) {
    const double a = lo + 2.0 * M_PI * k - angle0_;
    const double b = hi + 2.0 * M_PI * k - angle0_;
    if (b < 0.0 || a > inc * (n - 1)) continue;
    int first = a <= 0.0 ? 0 : static_cast<int>(std::ceil(a / inc - 1e-9));
    int last = static_cast<int>(std::floor(b / inc + 1e-9));
    if (last > n - 1) last = n - 1;
    if (first <= last) f(first, last);
  }
}

}  // namespace mirage::geometry

#endif  // MIRAGE_CORE_GEOMETRY_BEAM_FAN_H_
