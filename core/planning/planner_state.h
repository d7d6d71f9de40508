#ifndef MIRAGE_CORE_PLANNING_PLANNER_STATE_H_
#define MIRAGE_CORE_PLANNING_PLANNER_STATE_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace mirage::planning {

// What the learned pipelines remember between cycles. It travels to the client and back in
// PlanOutput::state, so any server replica can continue a robot's session.
struct PlannerState {
  enum class Recovery : uint8_t { kNone = 0, kTurn = 1, kBackUp = 2 };

  bool turning = false;  // LfH turn-in-place hysteresis: currently turning
  Recovery recovery = Recovery::kNone;
  int16_t cycles_left = 0;    // in the current recovery phase
  int8_t turn_direction = 1;  // +1 counter-clockwise, -1 clockwise
  uint32_t cycle = 0;         // cycles since the session started (seeds the safety check)
};

// Which planner wrote a state; a state is only accepted by the kind that wrote it.
enum class StateKind : uint8_t { kLfh = 'L', kHlsd = 'H' };

// Whose a state is: the planner kind and the model, by the model's name (its CRC-32C in the
// bytes). A state is accepted only by the model that wrote it: one policy's turn hysteresis
// or recovery phase means nothing to another's session. The name, not the model's version,
// so a hot reload of the same policy (new weights under the same name) keeps the sessions
// that are open, and so does a move to any replica that serves the policy; HLSD served with
// and without the safety layer (NAME and NAME-safety) is one model.
struct StateOwner {
  StateOwner(StateKind planner_kind, absl::string_view name);
  StateKind kind;
  uint32_t model;          // CRC-32C of the model name
  std::string model_name;  // for messages
};

// 20 bytes: magic "MS", format version 2, kind, the fields, the model's tag, CRC-32C of the
// first 16 bytes.
std::string EncodeState(const PlannerState& state, const StateOwner& owner);

// Empty bytes are the start of a session (default state). Anything else must be a state that
// EncodeState wrote for 'owner': otherwise InvalidArgument saying what is wrong (size, magic,
// version, kind, model, checksum or a field out of range). The message quotes none of the
// bytes.
absl::StatusOr<PlannerState> DecodeState(absl::string_view bytes, const StateOwner& owner);

}  // namespace mirage::planning

#endif  // MIRAGE_CORE_PLANNING_PLANNER_STATE_H_
