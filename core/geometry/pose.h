#ifndef MIRAGE_CORE_GEOMETRY_POSE_H_
#define MIRAGE_CORE_GEOMETRY_POSE_H_

#include <cmath>

namespace mirage::geometry {

// A 2-D point or vector, metres.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  double Dot(Vec2 o) const { return x * o.x + y * o.y; }
  double Cross(Vec2 o) const { return x * o.y - y * o.x; }
  // Plain sqrt, not std::hypot: metre-scale values cannot overflow, and hypot is ~10x slower.
  double Norm() const { return std::sqrt(x * x + y * y); }
  double SquaredNorm() const { return x * x + y * y; }
};

// Wraps an angle to (-pi, pi].
double NormalizeAngle(double a);

// 'p' when |p| <= radius, else the point at 'radius' in p's direction ('radius' > 0). Exact
// in direction for every finite 'p', however large: it is scaled by its larger coordinate
// before any square is taken, so nothing overflows (Norm() of a point 1e200 m away is inf).
// Requests bring coordinates of any size; this is how they become metre-scale.
Vec2 ClampNorm(Vec2 p, double radius);

// A planar pose: position (metres) and heading 'yaw' (radians, counter-clockwise from +x).
// As a transform it maps points from its own frame into the parent frame.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Vec2 Position() const { return {x, y}; }
  // Point in this pose's frame -> parent frame.
  Vec2 Transform(Vec2 p) const;
  // Direction (no translation) in this pose's frame -> parent frame.
  Vec2 Rotate(Vec2 d) const;
  // Point in the parent frame -> this pose's frame.
  Vec2 InverseTransform(Vec2 p) const;
  // this * other: 'other' expressed in this pose's frame, returned in the parent frame.
  Pose2 Compose(const Pose2& other) const;
  Pose2 Inverse() const;
  // 'other' (parent frame) expressed in this pose's frame.
  Pose2 Relative(const Pose2& other) const { return Inverse().Compose(other); }
};

}  // namespace mirage::geometry

#endif  // MIRAGE_CORE_GEOMETRY_POSE_H_
