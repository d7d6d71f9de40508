#ifndef MIRAGE_CORE_ROBOT_UNICYCLE_H_
#define MIRAGE_CORE_ROBOT_UNICYCLE_H_

#include "absl/status/status.h"
#include "core/geometry/pose.h"

namespace mirage::robot {

// A velocity command or measurement: linear 'v' (m/s, forward) and angular 'w' (rad/s, CCW).
struct Twist {
  double v = 0.0;
  double w = 0.0;
};

// Velocity and acceleration limits of a differential-drive robot. Defaults: a Jackal.
struct Limits {
  double v_min = -0.5;         // m/s (reverse)
  double v_max = 2.0;          // m/s
  double w_max = 3.14;         // rad/s, symmetric
  double linear_accel = 2.0;   // m/s^2, symmetric
  double angular_accel = 6.0;  // rad/s^2, symmetric

  // The command clamped into the velocity bounds.
  Twist Clamp(Twist t) const;
  // The velocity reachable from 'current' towards 'target' within one period 'dt' (seconds):
  // clamped into the velocity bounds, then each component moved by at most accel * dt.
  Twist Step(Twist current, Twist target, double dt) const;
  // InvalidArgument unless v_min <= 0 <= v_max and the others are finite and positive.
  absl::Status Validate() const;
};

// Exact unicycle motion: the pose after driving at constant (v, w) for 'dt' seconds
// (a circular arc, or a straight line when w is zero).
geometry::Pose2 Integrate(const geometry::Pose2& pose, Twist velocity, double dt);

// A differential-drive robot: the pose and velocity it has, and the limits it obeys.
class Unicycle {
 public:
  Unicycle(const Limits& limits, const geometry::Pose2& pose) : limits_(limits), pose_(pose) {}

  // Applies 'command' for 'dt' seconds: the velocity moves towards it within the acceleration
  // limits, then the robot follows the arc of the new velocity.
  void Step(Twist command, double dt);

  const geometry::Pose2& pose() const { return pose_; }
  const Twist& velocity() const { return velocity_; }
  const Limits& limits() const { return limits_; }

 private:
  Limits limits_;
  geometry::Pose2 pose_;
  Twist velocity_;
};

}  // namespace mirage::robot

#endif  // MIRAGE_CORE_ROBOT_UNICYCLE_H_
