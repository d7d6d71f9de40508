#include "core/planning/scan_resampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mirage::planning {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

bool SameMount(const geometry::Pose2& a, const geometry::Pose2& b) {
  return std::abs(a.x - b.x) < 1e-6 && std::abs(a.y - b.y) < 1e-6 &&
         std::abs(geometry::NormalizeAngle(a.yaw - b.yaw)) < 1e-6;
}

// Same beams to within 1e-5 rad at every beam (a layout that travelled as sensor_msgs float32
// angles still counts as the same; beams are thousandths of a radian apart).
bool SameBeams(const geometry::LidarSpec& a, const geometry::LidarSpec& b) {
  return a.beams == b.beams && std::abs(a.angle_min - b.angle_min) < 1e-5 &&
         std::abs(a.angle_increment - b.angle_increment) * (a.beams - 1) < 1e-5;
}

// Source beam angle of the target beam's direction 'a' (sensor frames share the mount), as a
// fractional source index.
double SourceIndex(const geometry::LidarSpec& src, double a) {
  const double rel = geometry::NormalizeAngle(a - src.angle_min);
  // Angles are measured from angle_min counter-clockwise, within [0, 2 pi).
  const double wrapped = rel < 0.0 ? rel + 2.0 * M_PI : rel;
  return src.beams == 1 ? 0.0 : wrapped / src.angle_increment;
}

}  // namespace

float EffectiveRange(const Scan& scan, int i) {
  const float r = scan.ranges[i];
  if (!(r <= scan.layout.range_max) || r < scan.layout.range_min) return kInf;
  return r;
}

void ScanResampler::Resample(const Scan& scan, float* out) const {
  const geometry::LidarSpec& src = scan.layout;
  const int n = target_.beams;
  if (SameMount(src.mount, target_.mount)) {
    if (SameBeams(src, target_)) {
      for (int i = 0; i < n; ++i) out[i] = EffectiveRange(scan, i);
      return;
    }
    const double half = 0.5 * target_.angle_increment;
    const double last = src.beams - 1;
    for (int j = 0; j < n; ++j) {
      const double a = target_.BeamAngle(j);
      const double lo = SourceIndex(src, a - half);
      const double hi = lo + 2.0 * half / std::max(src.angle_increment, 1e-12);
      float best = kInf;
      bool any = false;
      // The source beams in the bin, clamped to the source in double before the int casts: the
      // loop is never longer than the source has beams, whatever the increments.
      const int first = static_cast<int>(std::clamp(std::ceil(lo), 0.0, last + 1.0));
      const int end = static_cast<int>(std::clamp(std::floor(hi), -1.0, last));
      for (int i = first; i <= end; ++i) {
        any = true;
        best = std::min(best, EffectiveRange(scan, i));
      }
      if (!any) {
        const double c = SourceIndex(src, a);
        const double tolerance = 1e-6;
        if (c < -tolerance || c > last + tolerance) {
          best = kInf;  // outside the source's field of view
        } else {
          const int i0 = std::clamp(static_cast<int>(std::floor(c)), 0, src.beams - 1);
          const int i1 = std::min(i0 + 1, src.beams - 1);
          best = std::min(EffectiveRange(scan, i0), EffectiveRange(scan, i1));
        }
      }
      out[j] = best;
    }
    return;
  }
  // Different mounts: through the robot frame, nearest return per target bin.
  std::fill(out, out + n, kInf);
  const geometry::Pose2 to_target = target_.mount.Inverse().Compose(src.mount);
  const double inv = target_.beams == 1 ? 0.0 : 1.0 / target_.angle_increment;
  for (int i = 0; i < src.beams; ++i) {
    const float r = EffectiveRange(scan, i);
    if (!std::isfinite(r)) continue;
    const double a = src.BeamAngle(i);
    const geometry::Vec2 p = to_target.Transform({r * std::cos(a), r * std::sin(a)});
    const double angle = std::atan2(p.y, p.x);
    const double rel = geometry::NormalizeAngle(angle - target_.angle_min);
    const double idx = (rel < 0.0 ? rel + 2.0 * M_PI : rel) * inv;
    const int j = static_cast<int>(std::lround(idx));
    if (j < 0 || j >= n) continue;
    out[j] = std::min(out[j], static_cast<float>(p.Norm()));
  }
  // A coarser source leaves empty bins between returns of one surface: bridge gaps narrower
  // than one source increment (seen from the target) by linear interpolation.
  const int max_gap = static_cast<int>(std::ceil(src.angle_increment * inv)) + 1;  // target bins
  int prev = -1;
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(out[j])) continue;
    if (prev >= 0 && j - prev > 1 && j - prev <= max_gap) {
      for (int k = prev + 1; k < j; ++k) {
        const float f = static_cast<float>(k - prev) / static_cast<float>(j - prev);
        out[k] = out[prev] + f * (out[j] - out[prev]);
      }
    }
    prev = j;
  }
}

}  // namespace mirage::planning
