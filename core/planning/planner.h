#ifndef MIRAGE_CORE_PLANNING_PLANNER_H_
#define MIRAGE_CORE_PLANNING_PLANNER_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"
#include "core/robot/unicycle.h"

namespace mirage::planning {

// A LiDAR scan as sensor_msgs/LaserScan carries it: the beam layout (angles, range limits and
// the sensor's mount in the robot base frame) and one range per beam, metres from the sensor.
// +inf, or a value above range_max, is "no return"; a value below range_min is a reading the
// sensor flags as invalid and is discarded (treated as no return), as ROS does. NaN, -inf and
// negative values are errors.
struct Scan {
  geometry::LidarSpec layout;
  std::vector<float> ranges;
};

// What a planner is doing with the command it returns.
enum class Mode {
  kFollow,       // the policy's command, unmodified
  kTurnInPlace,  // v = 0, turning towards the path (LfH)
  kSlowDown,     // the policy's command, speed reduced by the safety check
  kRecovery,     // no safe command: turning or backing up
  kGoalReached,  // within the goal tolerance: zero velocity
};
absl::string_view ModeName(Mode mode);

// One control cycle's question. Frames: everything is in the robot base frame at the time of
// the scan (x forward, y left, metres). The planner keeps nothing between calls: behaviour that
// spans cycles (turn-in-place hysteresis, recovery) travels in 'state', the bytes the previous
// PlanOutput returned (empty on the first cycle).
struct PlanInput {
  Scan scan;
  geometry::Vec2 goal;                      // the navigation goal, robot frame
  robot::Twist velocity;                    // measured (odometry)
  std::vector<geometry::Vec2> global_path;  // optional: robot frame, from near the robot to the
                                            // goal (empty: the planner uses the goal alone)
  double max_speed = 0.0;                   // optional cap on |v| (m/s); 0: the planner's own
  std::string state;                        // opaque, from the previous cycle
};

// What the planner reports beside the command.
struct Diagnostics {
  geometry::Vec2 local_goal;           // unit vector the policy steered for, robot frame
  double collision_probability = 0.0;  // of the returned command, by the safety check (0: none)
  double compute_us = 0.0;             // wall time of Plan()
  bool planned_path = false;           // the planner planned its own path on the scan
  std::string reason;                  // why a non-follow mode was chosen (human readable)
};

struct PlanOutput {
  robot::Twist cmd;
  Mode mode = Mode::kFollow;
  Diagnostics diagnostics;
  std::string state;  // pass back in the next PlanInput
};

// What a planner is, for listings (ListPolicies) and logs.
struct PlannerInfo {
  std::string name;           // e.g. "hlsd-1.0"
  std::string kind;           // "lfh", "hlsd" or "dwa"
  std::string version;        // model version (file CRC and training provenance) or "builtin"
  geometry::LidarSpec lidar;  // the layout the planner works in (any scan is resampled to it)
  bool safety = false;        // a collision check and recovery guard the command
};

// The largest measured velocity a request may carry, in m/s for v and rad/s for w (as
// Hallucinate bounds its trajectories): the networks take it as an input, and far beyond
// what they were trained on their output is meaningless (or overflows the float inputs).
inline constexpr double kMaxMeasuredSpeed = 20.0;

// InvalidArgument naming the first problem: an invalid layout, a range count that does not
// match it, NaN/-inf/negative ranges, a non-finite goal, path points or max_speed, a velocity
// that is not finite or over kMaxMeasuredSpeed, a negative max_speed, or a path longer than
// 10000 points. Every finite goal and path point is valid, however far (local_goal.h: the
// planning reach).
absl::Status ValidatePlanInput(const PlanInput& input);

// OK for a finite network output; otherwise Internal naming 'model': weights that validate
// (finite) can still overflow to inf or NaN on some inputs, and such a command must never
// reach a robot. The model planners check every prediction with it.
absl::Status CheckNetworkOutput(const robot::Twist& cmd, const std::string& model);

// A local planner: one command per control cycle. Implementations are immutable after
// construction, so one instance may serve many threads at once.
class Planner {
 public:
  virtual ~Planner() = default;
  // The command for one cycle. InvalidArgument for input ValidatePlanInput refuses or a
  // 'state' this planner did not write; never a command computed from invalid input.
  virtual absl::StatusOr<PlanOutput> Plan(const PlanInput& input) const = 0;
  virtual const PlannerInfo& info() const = 0;
};

}  // namespace mirage::planning

#endif  // MIRAGE_CORE_PLANNING_PLANNER_H_
