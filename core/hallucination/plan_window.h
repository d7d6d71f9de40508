#ifndef MIRAGE_CORE_HALLUCINATION_PLAN_WINDOW_H_
#define MIRAGE_CORE_HALLUCINATION_PLAN_WINDOW_H_

#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "core/data/recorded_run.h"
#include "core/geometry/pose.h"
#include "core/robot/unicycle.h"

namespace mirage::hallucination {

// How much of the recorded future becomes the plan p = c_t .. c_{t+H} of one sample, and how
// densely the plan is kept (a pose is kept once the robot moved pose_spacing_m or turned
// yaw_spacing_rad since the last kept one). The plan ends at whichever comes first:
// horizon_s seconds or horizon_length_m metres of travel.
struct PlanConfig {
  double horizon_s = 8.0;
  double horizon_length_m = 2.75;
  double pose_spacing_m = 0.05;
  double yaw_spacing_rad = 0.1;

  absl::Status Validate() const;
};

// A plan in the robot frame at its first configuration (poses[0] is the identity).
struct Plan {
  std::vector<geometry::Pose2> poses;
  std::vector<double> arc_length;  // cumulative path length at each pose, metres
  robot::Twist velocity;           // measured at c_t
  robot::Twist action;             // commanded at c_t (the label)

  double Length() const { return arc_length.empty() ? 0.0 : arc_length.back(); }
  // The position at path length s (linear between kept poses), clamped to the plan's ends.
  geometry::Vec2 PositionAt(double s) const;
};

// The plan starting at run.records[index]; nullopt when the run ends before the horizon.
std::optional<Plan> ExtractPlan(const data::RecordedRun& run, size_t index,
                                const PlanConfig& config);

// Builds a plan from poses already in the robot frame (tests and inspection requests): the same
// spacing rule applies, but every pose is used (the caller chooses the horizon).
Plan PlanFromPoses(const std::vector<geometry::Pose2>& poses, const PlanConfig& config);

// Unit vector (robot frame) to the first plan position farther than 'distance' from the origin;
// the last position when none is (which may lie behind the robot for a tight loop); the final
// heading when the plan ends where it started.
geometry::Vec2 LocalGoal(const Plan& plan, double distance);

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_PLAN_WINDOW_H_
