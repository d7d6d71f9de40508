#include "core/planning/recovery.h"

#include <algorithm>

#include <cmath>

#include "absl/strings/str_format.h"
#include "core/common/rng.h"

namespace mirage::planning {
namespace {

// The policy's command through the check: kFollow or kSlowDown, or nullopt-like false.
bool TryPolicy(const SafetyCheck& check, robot::Twist policy, uint64_t seed, GuardedCommand* out) {
  robot::Twist cmd = policy;
  double p = 0.0;
  if (!check.MakeSafe(&cmd, &p, seed)) return false;
  out->cmd = cmd;
  out->collision_probability = p;
  if (cmd.v < policy.v - 1e-9) {
    out->mode = Mode::kSlowDown;
    out->reason = absl::StrFormat("speed %.2f -> %.2f m/s by the collision check", policy.v, cmd.v);
  } else {
    out->mode = Mode::kFollow;
  }
  return true;
}

}  // namespace

absl::Status RecoveryConfig::Validate() const {
  if (turn_cycles < 0 || turn_cycles > 10000 || backup_cycles < 0 || backup_cycles > 10000) {
    return absl::InvalidArgumentError(
        "recovery turn_cycles and backup_cycles must be in [0, 10000]");
  }
  if (!(std::isfinite(turn_speed) && turn_speed > 0.0)) {
    return absl::InvalidArgumentError("recovery turn_speed must be positive (rad/s)");
  }
  if (!(std::isfinite(backup_speed) && backup_speed <= 0.0)) {
    return absl::InvalidArgumentError("recovery backup_speed must be <= 0 (m/s, backwards)");
  }
  return absl::OkStatus();
}

GuardedCommand Guard(const SafetyCheck& check, const RecoveryConfig& recovery, robot::Twist policy,
                     geometry::Vec2 local_goal, PlannerState* state) {
  const uint64_t seed = common::Rng::DeriveSeed(0x5AFE, state->cycle);
  const double max_p = check.config().max_collision_probability;
  GuardedCommand out;
  using Recovery = PlannerState::Recovery;
  // A phase never has more cycles left than this configuration gives it: the state bytes come
  // from the client, and a checksum is no signature (a forged 32767 would back up for half an
  // hour).
  const int phase_cycles = state->recovery == Recovery::kTurn     ? recovery.turn_cycles
                           : state->recovery == Recovery::kBackUp ? recovery.backup_cycles
                                                                  : 0;
  state->cycles_left = static_cast<int16_t>(std::min<int>(state->cycles_left, phase_cycles));

  if (state->recovery == Recovery::kNone) {
    if (TryPolicy(check, policy, seed, &out)) return out;
    state->recovery = Recovery::kTurn;
    state->cycles_left = static_cast<int16_t>(recovery.turn_cycles);
    state->turn_direction = std::atan2(local_goal.y, local_goal.x) < 0.0 ? -1 : 1;
  } else if (state->recovery == Recovery::kTurn && TryPolicy(check, policy, seed, &out) &&
             out.cmd.v >= check.config().min_speed) {
    state->recovery = Recovery::kNone;  // the way is open again
    return out;
  }

  out = GuardedCommand{};
  out.mode = Mode::kRecovery;
  if (state->recovery == Recovery::kTurn) {
    const robot::Twist turn{0.0, state->turn_direction * recovery.turn_speed};
    const double p = check.CollisionProbability(turn, seed);
    if (state->cycles_left > 0 && p <= max_p) {
      --state->cycles_left;
      out.cmd = turn;
      out.collision_probability = p;
      out.reason = "recovery: no safe command, turning in place";
      return out;
    }
    state->recovery = Recovery::kBackUp;
    state->cycles_left = static_cast<int16_t>(recovery.backup_cycles);
  }
  // Backing up.
  const robot::Twist back{recovery.backup_speed, 0.0};
  const double p = check.CollisionProbability(back, seed);
  if (state->cycles_left > 0 && p <= max_p) {
    --state->cycles_left;
    out.cmd = back;
    out.collision_probability = p;
    out.reason = "recovery: backing up";
    if (state->cycles_left == 0) state->recovery = Recovery::kNone;
    return out;
  }
  // Nothing is safe: stand still and start over next cycle.
  state->recovery = Recovery::kNone;
  state->cycles_left = 0;
  out.cmd = {};
  out.reason = "recovery: no safe motion, stopped";
  return out;
}

}  // namespace mirage::planning
