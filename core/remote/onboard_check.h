#ifndef MIRAGE_CORE_REMOTE_ONBOARD_CHECK_H_
#define MIRAGE_CORE_REMOTE_ONBOARD_CHECK_H_

#include "absl/strings/string_view.h"
#include "core/planning/planner.h"
#include "core/planning/safety_check.h"
#include "core/robot/unicycle.h"

namespace mirage::remote {

// What the robot's own check did to a remote command.
enum class Verdict {
  kPassed,   // safe as it came
  kSlowed,   // v reduced until safe
  kTurning,  // no safe speed ahead, but its turn in place is safe: (0, w)
  kStopped,  // nothing safe: zero command
};
absl::string_view VerdictName(Verdict verdict);

struct Checked {
  robot::Twist cmd;
  Verdict verdict = Verdict::kPassed;
};

// The robot's side of a command: its measured velocity, the limits it moves within, and how
// long a command lasts before the next can change it.
struct Motion {
  robot::Twist measured;
  robot::Limits limits;
  double period_s = 0.05;
  double since_scan_s = 0.0;  // how old the scan is: the robot has moved on at 'measured' since
};

// The robot trusts no network: before a remote command reaches the motors it is checked against
// the newest local scan - is it safe to follow for one period and then brake to a stop? The
// motion is the robot's own: from the measured velocity towards the command within the
// acceleration limits for the period, then towards zero, in steps of config.step_s, the
// footprint's outline tested against the scan at each step (planning::SafetyCheck::Collides,
// as the LfH deployment's check). A command that fails is slowed (v x slow_factor down to
// min_speed), turned in place, or stopped - whatever the server said. When nothing keeps the
// padded outline clear (also when the robot is already inside the padding, next to a post) it
// is a stop, not a creep along the post on the bare outline. A command
// that is not finite is a stop; the others are first clamped into the limits. The motion
// starts where the robot is now: 'since_scan_s' at the measured velocity past the scan's pose.
// Outline points outside the scan's field of view are unknown and pass (a 270 degree LiDAR does
// not see behind the robot: a reverse command is checked only as far as the scan sees).
// 'config' gives the footprint (with its padding), step_s, slow_factor and min_speed; 'scan'
// must be valid (planning::ValidatePlanInput). Deterministic.
Checked CheckCommand(const planning::SafetyConfig& config, const planning::Scan& scan,
                     const Motion& motion, robot::Twist cmd);

// The robot-side check's footprint and steps: the whole Jackal outline (chassis and wheels,
// 0.458 x 0.416 m) plus 1 cm, tested every 25 ms. A guard against commands made stale by the
// link, not a second planner: the server's planners keep their own margins.
planning::SafetyConfig OnboardCheckConfig();

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_ONBOARD_CHECK_H_
