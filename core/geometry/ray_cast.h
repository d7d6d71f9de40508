#ifndef MIRAGE_CORE_GEOMETRY_RAY_CAST_H_
#define MIRAGE_CORE_GEOMETRY_RAY_CAST_H_

#include <limits>

#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"

namespace mirage::geometry {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// A ray origin + t * direction, t >= 0; 'direction' must be a unit vector so t is metres.
struct Ray {
  Vec2 origin;
  Vec2 direction;
};

// Distance along the ray to the first point of the circle (0 when the origin is inside),
// or kNoHit.
double RayCast(const Ray& ray, const Circle& circle);

// Distance along the ray to the segment, or kNoHit. A segment lying along the ray counts from
// its nearest point ahead of the origin.
double RayCast(const Ray& ray, const Segment& segment);

// Distance along the ray to the first point of the box (0 when the origin is inside), or kNoHit.
double RayCast(const Ray& ray, const OrientedBox& box);

// The parameter interval [t_in, t_out] in which the infinite line origin + t * direction lies
// inside the closed box; false when the line misses it. t_in may be negative.
bool LineBoxInterval(const Ray& ray, const OrientedBox& box, double* t_in, double* t_out);

}  // namespace mirage::geometry

#endif  // MIRAGE_CORE_GEOMETRY_RAY_CAST_H_
