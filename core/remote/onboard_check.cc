#include "core/remote/onboard_check.h"

namespace mirage::remote {

absl::string_view VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPassed:
      return "passed";
    case Verdict::kSlowed:
      return "slowed";
    case Verdict::kStopped:
      return "stopped";
  }
  return "unknown";
}

Checked CheckCommand(const planning::SafetyConfig& config, const planning::Scan& scan,
                     robot::Twist cmd, uint64_t seed) {
  const planning::SafetyCheck check(config, scan);
  Checked out;
  out.cmd = cmd;
  if (check.MakeSafe(&out.cmd, &out.collision_probability, seed)) {
    out.verdict = out.cmd.v == cmd.v ? Verdict::kPassed : Verdict::kSlowed;
    return out;
  }
  out.cmd = robot::Twist{};
  out.verdict = Verdict::kStopped;
  out.collision_probability = check.CollisionProbability(out.cmd, seed);
  return out;
}

}  // namespace mirage::remote
