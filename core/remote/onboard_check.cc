#include "core/remote/onboard_check.h"

#include <cmath>
#include <optional>

namespace mirage::remote {
namespace {

constexpr double kMaxBrakingS = 10.0;  // a robot that has not stopped by then is not checked on

// Whether following 'cmd' for a period and then braking keeps the outline off the scan.
bool SafeToFollow(const planning::SafetyCheck& check, const Motion& m, robot::Twist cmd,
                  double step_s) {
  robot::Twist v = m.measured;
  geometry::Pose2 pose = robot::Integrate(geometry::Pose2{}, v, m.since_scan_s);
  for (double t = 0.0; t < kMaxBrakingS;) {
    const robot::Twist target = t < m.period_s - 1e-9 ? cmd : robot::Twist{};
    v = m.limits.Step(v, target, step_s);
    pose = robot::Integrate(pose, v, step_s);
    t += step_s;
    if (check.Collides(pose)) return false;
    if (t >= m.period_s && v.v == 0.0 && v.w == 0.0) return true;
  }
  return true;
}

// The command as is, slowed until safe, or turned in place; nullopt when none of them is.
std::optional<Checked> FirstSafe(const planning::SafetyConfig& config, const planning::Scan& scan,
                                 const Motion& m, robot::Twist cmd) {
  const planning::SafetyCheck check(config, scan);
  if (SafeToFollow(check, m, cmd, config.step_s)) return Checked{cmd, Verdict::kPassed};
  for (robot::Twist slow = cmd; std::abs(slow.v) * config.slow_factor >= config.min_speed;) {
    slow.v *= config.slow_factor;
    if (SafeToFollow(check, m, slow, config.step_s)) return Checked{slow, Verdict::kSlowed};
  }
  const robot::Twist turn{0.0, cmd.w};
  if (cmd.w != 0.0 && SafeToFollow(check, m, turn, config.step_s)) {
    return Checked{turn, Verdict::kTurning};
  }
  return std::nullopt;
}

}  // namespace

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
                     const Motion& motion, robot::Twist cmd) {
  const bool finite = std::isfinite(cmd.v) && std::isfinite(cmd.w) &&
                      std::isfinite(motion.measured.v) && std::isfinite(motion.measured.w) &&
                      std::isfinite(motion.since_scan_s);
  if (!finite) return Checked{robot::Twist{}, Verdict::kStopped};
  cmd = motion.limits.Clamp(cmd);
  if (std::optional<Checked> safe = FirstSafe(config, scan, motion, cmd)) return *safe;
  // Nothing keeps the padded outline clear. (Falling back to the bare outline would let the
  // robot creep along a post and graze it: in the link sweep, DWA at 200 ms collided in 35 runs
  // that way. A stop is safe; the planner's next horizon may back off.)
  return Checked{robot::Twist{}, Verdict::kStopped};
}

planning::SafetyConfig OnboardCheckConfig() {
  planning::SafetyConfig c;
  c.rollouts = 1;
  c.v_noise = 0.0;
  c.w_noise = 0.0;
  c.step_s = 0.025;
  c.footprint = geometry::Footprint{0.458, 0.416, 0.01, 0.0};
  return c;
}

}  // namespace mirage::remote
