#include "core/remote/onboard_check.h"

namespace mirage::remote {

absl::string_view VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPassed:
      return "passed";
    case Verdict::kSlowed:
      return "slowed";
    case Verdict::kTurning:
      return "turning";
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
  const robot::Twist turn{0.0, cmd.w};
  if (cmd.w != 0.0) {
    const double p = check.CollisionProbability(turn, seed);
    if (p <= config.max_collision_probability) {
      out.cmd = turn;
      out.verdict = Verdict::kTurning;
      out.collision_probability = p;
      return out;
    }
  }
  out.cmd = robot::Twist{};
  out.verdict = Verdict::kStopped;
  out.collision_probability = check.CollisionProbability(out.cmd, seed);
  return out;
}

planning::SafetyConfig OnboardCheckConfig() {
  planning::SafetyConfig c;
  c.rollouts = 1;
  c.v_noise = 0.0;
  c.w_noise = 0.0;
  c.steps = 6;
  c.step_s = 0.05;
  c.footprint = geometry::Footprint{0.458, 0.416, 0.01, 0.0};
  c.max_collision_probability = 0.0;
  return c;
}

}  // namespace mirage::remote
