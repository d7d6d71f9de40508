#include "core/sim/robot_outline.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/quote.h"

namespace mirage::sim {

geometry::OrientedBox OutlinePart::At(const geometry::Pose2& pose) const {
  geometry::OrientedBox box;
  box.cos_yaw = std::cos(pose.yaw);
  box.sin_yaw = std::sin(pose.yaw);
  box.centre = {pose.x + box.cos_yaw * centre_x - box.sin_yaw * centre_y,
                pose.y + box.sin_yaw * centre_x + box.cos_yaw * centre_y};
  box.half_length = 0.5 * length;
  box.half_width = 0.5 * width;
  return box;
}

double RobotOutline::BoundingRadius() const {
  double r = 0.0;
  for (const OutlinePart& p : parts) {
    r = std::max(
        r, std::hypot(std::abs(p.centre_x) + 0.5 * p.length, std::abs(p.centre_y) + 0.5 * p.width));
  }
  return r;
}

absl::Status RobotOutline::Validate() const {
  if (parts.empty()) return absl::InvalidArgumentError("the robot outline has no parts");
  for (const OutlinePart& p : parts) {
    if (!(std::isfinite(p.centre_x) && std::isfinite(p.centre_y) && std::isfinite(p.length) &&
          p.length > 0.0 && std::isfinite(p.width) && p.width > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "outline part '", p.name, "' needs a finite centre and finite positive sizes"));
    }
  }
  return absl::OkStatus();
}

const char* OutlineKindName(OutlineKind kind) {
  switch (kind) {
    case OutlineKind::kJackal:
      return "jackal";
    case OutlineKind::kChassis:
      return "chassis";
    case OutlineKind::kFenders:
      return "fenders";
  }
  return "jackal";
}

absl::StatusOr<OutlineKind> ParseOutlineKind(absl::string_view name) {
  for (OutlineKind k : {OutlineKind::kJackal, OutlineKind::kChassis, OutlineKind::kFenders}) {
    if (name == OutlineKindName(k)) return k;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown robot outline ", common::QuoteForMessage(name),
                   ": one of jackal (chassis and wheels), chassis, fenders"));
}

RobotOutline JackalOutline(OutlineKind kind) { return JackalOutline(kind, JackalConfig{}); }

RobotOutline JackalOutline(OutlineKind kind, const JackalConfig& jackal) {
  RobotOutline outline;
  outline.parts.push_back({"chassis", 0.0, 0.0, jackal.chassis_length, jackal.chassis_width});
  if (kind == OutlineKind::kChassis) return outline;
  struct Corner {
    const char* name;
    double sx, sy;
  };
  for (const Corner& c : {Corner{"wheel_fl", 1, 1}, Corner{"wheel_fr", 1, -1},
                          Corner{"wheel_rl", -1, 1}, Corner{"wheel_rr", -1, -1}}) {
    outline.parts.push_back({c.name, c.sx * jackal.wheel_x, c.sy * jackal.wheel_y,
                             2.0 * jackal.wheel_radius, jackal.wheel_width});
  }
  if (kind == OutlineKind::kFenders) {
    outline.parts.push_back({"fenders", 0.0, 0.0, jackal.fender_length, jackal.fender_width});
  }
  return outline;
}

int FirstContactPart(const RobotOutline& outline, const geometry::Pose2& pose,
                     const std::vector<geometry::Circle>& obstacles) {
  const double reach = outline.BoundingRadius();
  const geometry::Vec2 centre{pose.x, pose.y};
  int first = -1;
  for (const geometry::Circle& c : obstacles) {
    const double r = reach + c.radius;
    if ((c.centre - centre).SquaredNorm() > r * r) continue;
    const int end = first < 0 ? static_cast<int>(outline.parts.size()) : first;
    for (int i = 0; i < end; ++i) {
      if (outline.parts[i].At(pose).Distance(c.centre) <= c.radius) {
        first = i;
        break;
      }
    }
    if (first == 0) break;
  }
  return first;
}

}  // namespace mirage::sim
