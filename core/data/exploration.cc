#include "core/data/exploration.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/rng.h"

namespace mirage::data {

absl::Status ExplorationConfig::Validate() const {
  if (absl::Status s = limits.Validate(); !s.ok()) return s;
  auto bad = [](const std::string& what) { return absl::InvalidArgumentError(what); };
  if (!(std::isfinite(v_min) && std::isfinite(v_max) && v_min <= v_max)) {
    return bad(absl::StrCat("exploration needs v_min <= v_max, got ", v_min, " .. ", v_max));
  }
  if (v_min < limits.v_min || v_max > limits.v_max) {
    return bad(absl::StrCat("exploration speeds [", v_min, ", ", v_max,
                            "] exceed the robot limits [", limits.v_min, ", ", limits.v_max, "]"));
  }
  if (!(std::isfinite(w_max) && w_max >= 0.0 && w_max <= limits.w_max)) {
    return bad(absl::StrCat("exploration w_max must be in [0, ", limits.w_max, "], got ", w_max));
  }
  if (!(hold_min_s > 0.0 && hold_max_s >= hold_min_s && std::isfinite(hold_max_s))) {
    return bad(absl::StrCat("exploration needs 0 < hold_min_s <= hold_max_s, got ", hold_min_s,
                            " .. ", hold_max_s));
  }
  if (!(command_linear_accel > 0.0 && command_angular_accel > 0.0 &&
        std::isfinite(command_linear_accel) && std::isfinite(command_angular_accel))) {
    return bad("exploration command accelerations must be positive");
  }
  if (!(rate_hz >= 1.0 && rate_hz <= 1000.0)) {
    return bad(absl::StrCat("exploration rate_hz must be in [1, 1000], got ", rate_hz));
  }
  if (!(duration_s > 0.0 && duration_s <= 86400.0)) {
    return bad(absl::StrCat("exploration duration_s must be in (0, 86400], got ", duration_s));
  }
  return absl::OkStatus();
}

ExplorationConfig ExplorationPresetD04() { return ExplorationConfig{}; }

ExplorationConfig ExplorationPresetD10() {
  ExplorationConfig c;
  c.dataset = "d1.0";
  c.v_min = 0.0;
  c.v_max = 1.0;
  return c;
}

absl::StatusOr<ExplorationConfig> ExplorationPreset(const std::string& name) {
  if (name == "d0.4") return ExplorationPresetD04();
  if (name == "d1.0") return ExplorationPresetD10();
  return absl::InvalidArgumentError(
      absl::StrCat("unknown data set '", name, "': expected d0.4 or d1.0"));
}

absl::StatusOr<RecordedRun> Explore(const ExplorationConfig& config, uint64_t seed) {
  if (absl::Status s = config.Validate(); !s.ok()) return s;
  common::Rng rng(seed);
  const double dt = 1.0 / config.rate_hz;
  const auto steps = static_cast<size_t>(std::llround(config.duration_s * config.rate_hz));

  RecordedRun run;
  run.dataset = config.dataset;
  run.seed = seed;
  run.rate_hz = config.rate_hz;
  run.provenance = absl::StrFormat(
      "exploration dataset=%s v=[%g,%g] w_max=%g hold=[%g,%g]s cmd_accel=%g/%g rate=%gHz "
      "duration=%gs limits v=[%g,%g] w_max=%g accel=%g/%g seed=%d",
      config.dataset, config.v_min, config.v_max, config.w_max, config.hold_min_s,
      config.hold_max_s, config.command_linear_accel, config.command_angular_accel, config.rate_hz,
      config.duration_s, config.limits.v_min, config.limits.v_max, config.limits.w_max,
      config.limits.linear_accel, config.limits.angular_accel, seed);
  run.records.reserve(steps + 1);

  robot::Limits command_limits = config.limits;
  command_limits.linear_accel = config.command_linear_accel;
  command_limits.angular_accel = config.command_angular_accel;

  robot::Unicycle robot(config.limits, geometry::Pose2{});
  robot::Twist command, target;
  double next_change = 0.0;
  for (size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t >= next_change) {
      target = {rng.Uniform(config.v_min, config.v_max), rng.Uniform(-config.w_max, config.w_max)};
      next_change = t + rng.Uniform(config.hold_min_s, config.hold_max_s);
    }
    command = command_limits.Step(command, target, dt);
    run.records.push_back({t, robot.pose(), robot.velocity(), command});
    robot.Step(command, dt);
  }
  return run;
}

}  // namespace mirage::data
