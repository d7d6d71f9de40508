#ifndef MIRAGE_CORE_REMOTE_ONBOARD_CHECK_H_
#define MIRAGE_CORE_REMOTE_ONBOARD_CHECK_H_

#include <cstdint>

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
  double collision_probability = 0.0;  // of the command sent on
};

// The robot trusts no network: before a remote command reaches the motors it is checked against
// the newest local scan with the LfH deployment's collision check (planning::SafetyCheck:
// rollouts of the footprint over the look-ahead), and slowed until safe, turned in place when
// only that is safe, or stopped - whatever the server said. 'scan' must be valid
// (planning::ValidatePlanInput). Deterministic: 'seed' picks the rollouts' noise.
Checked CheckCommand(const planning::SafetyConfig& config, const planning::Scan& scan,
                     robot::Twist cmd, uint64_t seed);

// The robot-side check's settings: a guard against commands made stale by the link, not a
// second planner - the nominal command only (one rollout, no noise), 0.3 s ahead, the whole
// Jackal outline (chassis and wheels) plus 1 cm. The server's planners keep their own margins;
// the LfH pipeline's check (SafetyConfig's defaults) is stricter, with its recovery behind it.
planning::SafetyConfig OnboardCheckConfig();

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_ONBOARD_CHECK_H_
