#include "core/geometry/ray_cast.h"

#include <algorithm>
#include <cmath>

namespace mirage::geometry {

double RayCast(const Ray& ray, const Circle& circle) {
  const Vec2 oc = ray.origin - circle.centre;
  const double c = oc.SquaredNorm() - circle.radius * circle.radius;
  if (c <= 0.0) return 0.0;
  const double b = oc.Dot(ray.direction);
  if (b >= 0.0) return kNoHit;  // Outside and pointing away.
  const double disc = b * b - c;
  if (disc < 0.0) return kNoHit;
  return -b - std::sqrt(disc);
}

double RayCast(const Ray& ray, const Segment& segment) {
  const Vec2 e = segment.b - segment.a;
  const Vec2 w = segment.a - ray.origin;
  const double denom = ray.direction.Cross(e);
  const double scale = std::max(e.Norm(), 1e-12);
  if (std::abs(denom) <= 1e-12 * scale) {
    // Parallel: a hit only when collinear.
    if (std::abs(w.Cross(ray.direction)) > 1e-12) return kNoHit;
    const double ta = w.Dot(ray.direction);
    const double tb = (segment.b - ray.origin).Dot(ray.direction);
    if (ta < 0.0 && tb < 0.0) return kNoHit;
    if (ta <= 0.0 || tb <= 0.0) return 0.0;  // The origin lies on the segment.
    return std::min(ta, tb);
  }
  const double t = w.Cross(e) / denom;
  const double u = w.Cross(ray.direction) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return kNoHit;
  return t;
}

bool LineBoxInterval(const Ray& ray, const OrientedBox& box, double* t_in, double* t_out) {
  // Slab method in the box frame.
  const Vec2 o = box.ToLocal(ray.origin);
  const double dx = box.cos_yaw * ray.direction.x + box.sin_yaw * ray.direction.y;
  const double dy = -box.sin_yaw * ray.direction.x + box.cos_yaw * ray.direction.y;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  auto slab = [&](double origin, double dir, double half) {
    if (std::abs(dir) < 1e-15) return std::abs(origin) <= half;
    const double inv = 1.0 / dir;
    double a = (-half - origin) * inv, b = (half - origin) * inv;
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    return lo <= hi;
  };
  if (!slab(o.x, dx, box.half_length) || !slab(o.y, dy, box.half_width)) return false;
  *t_in = lo;
  *t_out = hi;
  return true;
}

double RayCast(const Ray& ray, const OrientedBox& box) {
  double t_in, t_out;
  if (!LineBoxInterval(ray, box, &t_in, &t_out) || t_out < 0.0) return kNoHit;
  return std::max(t_in, 0.0);
}

}  // namespace mirage::geometry
