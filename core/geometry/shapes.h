#ifndef MIRAGE_CORE_GEOMETRY_SHAPES_H_
#define MIRAGE_CORE_GEOMETRY_SHAPES_H_

#include <algorithm>
#include <cmath>

#include "core/geometry/pose.h"

namespace mirage::geometry {

// A disc obstacle: centre and radius in metres.
struct Circle {
  Vec2 centre;
  double radius = 0.0;
};

// A line segment (an infinitely thin wall) from 'a' to 'b'.
struct Segment {
  Vec2 a;
  Vec2 b;
  double Length() const { return (b - a).Norm(); }
};

// A rectangle with centre, heading and half extents along its own x (length) and y (width).
// Stores the heading's cosine and sine so tests in hot loops need no trigonometry.
struct OrientedBox {
  Vec2 centre;
  double cos_yaw = 1.0;
  double sin_yaw = 0.0;
  double half_length = 0.0;
  double half_width = 0.0;

  // Point in the world -> box frame (x along the length).
  Vec2 ToLocal(Vec2 p) const {
    const double dx = p.x - centre.x, dy = p.y - centre.y;
    return {cos_yaw * dx + sin_yaw * dy, -sin_yaw * dx + cos_yaw * dy};
  }
  // True when 'p' is inside or within 'tolerance' metres outside the boundary.
  bool Contains(Vec2 p, double tolerance = 0.0) const {
    const Vec2 l = ToLocal(p);
    return std::abs(l.x) <= half_length + tolerance && std::abs(l.y) <= half_width + tolerance;
  }
  // Euclidean distance from 'p' to the box (0 inside).
  double Distance(Vec2 p) const {
    const Vec2 l = ToLocal(p);
    const double dx = std::max(std::abs(l.x) - half_length, 0.0);
    const double dy = std::max(std::abs(l.y) - half_width, 0.0);
    return std::sqrt(dx * dx + dy * dy);
  }
  // Radius of the circumscribed circle.
  double BoundingRadius() const {
    return std::sqrt(half_length * half_length + half_width * half_width);
  }
  // Corner k in 0..3, counter-clockwise starting at (+l, +w).
  Vec2 Corner(int k) const {
    const double sl = (k == 0 || k == 3) ? half_length : -half_length;
    const double sw = (k < 2) ? half_width : -half_width;
    return {centre.x + cos_yaw * sl - sin_yaw * sw, centre.y + sin_yaw * sl + cos_yaw * sw};
  }
};

// Distance from 'p' to the segment.
inline double PointSegmentDistance(Vec2 p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.SquaredNorm();
  double u = len2 > 0.0 ? (p - s.a).Dot(d) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return (p - (s.a + d * u)).Norm();
}

}  // namespace mirage::geometry

#endif  // MIRAGE_CORE_GEOMETRY_SHAPES_H_
