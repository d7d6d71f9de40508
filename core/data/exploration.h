#ifndef MIRAGE_CORE_DATA_EXPLORATION_H_
#define MIRAGE_CORE_DATA_EXPLORATION_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/data/recorded_run.h"
#include "core/robot/unicycle.h"

namespace mirage::data {

// A random exploration policy in empty space. Every 'hold' seconds (uniform in
// [hold_min_s, hold_max_s]) it draws a new target: v uniform in [v_min, v_max], w uniform in
// [-w_max, w_max]. The command moves towards the target within the command accelerations (so
// commands change smoothly), and the robot follows the command within its own limits.
struct ExplorationConfig {
  std::string dataset = "d0.4";
  double v_min = 0.38;  // m/s
  double v_max = 0.42;  // m/s
  double w_max = 1.57;  // rad/s
  double hold_min_s = 0.5;
  double hold_max_s = 2.0;
  double command_linear_accel = 1.0;   // m/s^2
  double command_angular_accel = 3.0;  // rad/s^2
  double rate_hz = 50.0;               // recording (and integration) rate
  double duration_s = 600.0;
  robot::Limits limits;

  absl::Status Validate() const;
};

// D_0.4: v about constant 0.4 m/s, w in [-1.57, 1.57] rad/s.
ExplorationConfig ExplorationPresetD04();
// D_1.0: v in [0, 1.0] m/s, w in [-1.57, 1.57] rad/s.
ExplorationConfig ExplorationPresetD10();
// The preset for "d0.4" or "d1.0"; InvalidArgument for any other name.
absl::StatusOr<ExplorationConfig> ExplorationPreset(const std::string& name);

// Drives the policy from the origin for duration_s and records every 1/rate_hz seconds.
// Deterministic for a seed.
absl::StatusOr<RecordedRun> Explore(const ExplorationConfig& config, uint64_t seed);

}  // namespace mirage::data

#endif  // MIRAGE_CORE_DATA_EXPLORATION_H_
