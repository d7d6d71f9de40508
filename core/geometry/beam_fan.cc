#include "core/geometry/beam_fan.h"

#include <algorithm>
#include <cmath>

namespace mirage::geometry {
namespace {

// A small angular margin so a beam grazing a corner is still tested.
constexpr double kSectorMargin = 1e-6;

}  // namespace

BeamFan::BeamFan(const LidarSpec& spec) : spec_(spec), angle0_(spec.mount.yaw + spec.angle_min) {
  cos_.resize(spec.beams);
  sin_.resize(spec.beams);
  for (int i = 0; i < spec.beams; ++i) {
    const double a = angle0_ + spec.angle_increment * i;
    cos_[i] = std::cos(a);
    sin_[i] = std::sin(a);
  }
}

bool BeamFan::BoxSector(const OrientedBox& box, double* lo, double* hi) const {
  const Vec2 o = origin();
  if (box.Contains(o)) return false;
  const Vec2 c = box.centre - o;
  const double centre_angle = std::atan2(c.y, c.x);
  double dmin = 0.0, dmax = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Vec2 p = box.Corner(k) - o;
    const double d = std::atan2(c.Cross(p), c.Dot(p));
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  *lo = centre_angle + dmin - kSectorMargin;
  *hi = centre_angle + dmax + kSectorMargin;
  return true;
}

bool BeamFan::SegmentSector(const Segment& s, double* lo, double* hi) const {
  const Vec2 a = s.a - origin(), b = s.b - origin();
  if (PointSegmentDistance(origin(), s) < 1e-9) return false;
  const double angle_a = std::atan2(a.y, a.x);
  const double delta = std::atan2(a.Cross(b), a.Dot(b));  // signed sweep a -> b, |.| < pi
  *lo = angle_a + std::min(delta, 0.0) - kSectorMargin;
  *hi = angle_a + std::max(delta, 0.0) + kSectorMargin;
  return true;
}

bool BeamFan::CircleSector(const Circle& c, double* lo, double* hi) const {
  const Vec2 d = c.centre - origin();
  const double dist = d.Norm();
  if (dist <= c.radius) return false;
  const double centre_angle = std::atan2(d.y, d.x);
  const double half = std::asin(c.radius / dist);
  *lo = centre_angle - half - kSectorMargin;
  *hi = centre_angle + half + kSectorMargin;
  return true;
}

}  // namespace mirage::geometry
