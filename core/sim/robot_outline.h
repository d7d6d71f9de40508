#ifndef MIRAGE_CORE_SIM_ROBOT_OUTLINE_H_
#define MIRAGE_CORE_SIM_ROBOT_OUTLINE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"
#include "core/sim/jackal_model.h"

namespace mirage::sim {

// One rectangle of a robot's plan-view outline, in its base frame (x forward, y left), metres.
struct OutlinePart {
  std::string name;  // "chassis", "wheel_fl", ... (the physics model's geom names)
  double centre_x = 0.0;
  double centre_y = 0.0;
  double length = 0.0;  // along x
  double width = 0.0;   // along y

  // The part placed at a robot pose (world frame).
  geometry::OrientedBox At(const geometry::Pose2& pose) const;
};

// The robot's plan-view collision outline: the union of its parts. A run collides when any
// part touches an obstacle (closed sets: contact counts), the BARN harness's rule of any
// contact between any link and anything but the ground.
struct RobotOutline {
  std::vector<OutlinePart> parts;

  // The radius about the base origin that holds every part.
  double BoundingRadius() const;
  // InvalidArgument unless there is at least one part and every part's centre is finite and
  // its sizes finite and positive.
  absl::Status Validate() const;
};

// Which of the Jackal's outlines a simulator checks.
enum class OutlineKind {
  kJackal,   // chassis and the four wheels, the collision geometry of its Gazebo model
  kChassis,  // the chassis box alone (0.42 x 0.31 m): the old, kinder check, for comparison
  kFenders,  // chassis, wheels and the fenders' 0.508 x 0.430 m outline
};

// "jackal", "chassis", "fenders".
const char* OutlineKindName(OutlineKind kind);
// The inverse of OutlineKindName; InvalidArgument naming the choices otherwise.
absl::StatusOr<OutlineKind> ParseOutlineKind(absl::string_view name);

// The Jackal's plan-view outline of 'kind' from its dimensions (the physics model's geometry
// in plan view: the wheels are their cylinders' 2r x width rectangles).
RobotOutline JackalOutline(OutlineKind kind, const JackalConfig& jackal);
// The same for the default JackalConfig (no temporary at the call: GCC 12 mistakes one in a
// default member initializer for a dangling pointer once the constructor is inlined).
RobotOutline JackalOutline(OutlineKind kind);

// The index of the first part (in 'outline.parts' order) that touches a disc of 'obstacles'
// with the robot at 'pose', or -1 when none does.
int FirstContactPart(const RobotOutline& outline, const geometry::Pose2& pose,
                     const std::vector<geometry::Circle>& obstacles);
inline bool Collides(const RobotOutline& outline, const geometry::Pose2& pose,
                     const std::vector<geometry::Circle>& obstacles) {
  return FirstContactPart(outline, pose, obstacles) >= 0;
}

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_ROBOT_OUTLINE_H_
