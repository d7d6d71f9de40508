#include "core/geometry/pose.h"

#include <algorithm>

namespace mirage::geometry {

double NormalizeAngle(double a) {
  if (a > -M_PI && a <= M_PI) return a;  // the common case, without a libm call
  a = std::remainder(a, 2.0 * M_PI);     // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

Vec2 ClampNorm(Vec2 p, double radius) {
  const double m = std::max(std::abs(p.x), std::abs(p.y));
  if (!(m > 0.5 * radius)) return p;  // |p| <= sqrt(2) m <= radius: no square can overflow
  const Vec2 u{p.x / m, p.y / m};     // one coordinate is +-1: |u| in [1, sqrt(2)]
  const double n = u.Norm();
  if (m * n <= radius) return p;
  return u * (radius / n);
}

Vec2 Pose2::Rotate(Vec2 d) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * d.x - s * d.y, s * d.x + c * d.y};
}

Vec2 Pose2::Transform(Vec2 p) const {
  const Vec2 r = Rotate(p);
  return {r.x + x, r.y + y};
}

Vec2 Pose2::InverseTransform(Vec2 p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double dx = p.x - x, dy = p.y - y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

Pose2 Pose2::Compose(const Pose2& other) const {
  const Vec2 p = Transform(other.Position());
  return {p.x, p.y, NormalizeAngle(yaw + other.yaw)};
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-(c * x + s * y), s * x - c * y, NormalizeAngle(-yaw)};
}

}  // namespace mirage::geometry
