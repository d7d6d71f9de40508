#include "core/robot/unicycle.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::robot {

Twist Limits::Clamp(Twist t) const {
  return {std::clamp(t.v, v_min, v_max), std::clamp(t.w, -w_max, w_max)};
}

Twist Limits::Step(Twist current, Twist target, double dt) const {
  const Twist goal = Clamp(target);
  const double dv = linear_accel * dt, dw = angular_accel * dt;
  return {std::clamp(goal.v, current.v - dv, current.v + dv),
          std::clamp(goal.w, current.w - dw, current.w + dw)};
}

absl::Status Limits::Validate() const {
  const bool finite = std::isfinite(v_min) && std::isfinite(v_max) && std::isfinite(w_max) &&
                      std::isfinite(linear_accel) && std::isfinite(angular_accel);
  if (!finite || v_min > 0.0 || v_max <= 0.0 || w_max <= 0.0 || linear_accel <= 0.0 ||
      angular_accel <= 0.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "robot limits need v_min <= 0 < v_max and positive w_max and accelerations, got v [", v_min,
        ", ", v_max, "], w_max ", w_max, ", accel ", linear_accel, " / ", angular_accel));
  }
  return absl::OkStatus();
}

geometry::Pose2 Integrate(const geometry::Pose2& pose, Twist velocity, double dt) {
  const double dyaw = velocity.w * dt;
  geometry::Pose2 out;
  if (std::abs(dyaw) < 1e-9) {
    const double mid = pose.yaw + 0.5 * dyaw;
    out.x = pose.x + velocity.v * dt * std::cos(mid);
    out.y = pose.y + velocity.v * dt * std::sin(mid);
  } else {
    const double r = velocity.v / velocity.w;
    out.x = pose.x + r * (std::sin(pose.yaw + dyaw) - std::sin(pose.yaw));
    out.y = pose.y - r * (std::cos(pose.yaw + dyaw) - std::cos(pose.yaw));
  }
  out.yaw = geometry::NormalizeAngle(pose.yaw + dyaw);
  return out;
}

void Unicycle::Step(Twist command, double dt) {
  velocity_ = limits_.Step(velocity_, command, dt);
  pose_ = Integrate(pose_, velocity_, dt);
}

}  // namespace mirage::robot
