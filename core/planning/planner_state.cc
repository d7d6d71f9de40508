#include "core/planning/planner_state.h"

#include <cstring>

#include "absl/strings/str_cat.h"
#include "core/common/byte_io.h"
#include "core/common/crc32c.h"

namespace mirage::planning {
namespace {

constexpr size_t kStateSize = 20;
constexpr size_t kCrcOffset = 16;
constexpr uint8_t kVersion = 2;

}  // namespace

StateOwner::StateOwner(StateKind planner_kind, absl::string_view name)
    : kind(planner_kind), model(common::Crc32c(name.data(), name.size())), model_name(name) {}

std::string EncodeState(const PlannerState& state, const StateOwner& owner) {
  // Flags: bit 0 turning, bit 7 clockwise turn direction.
  const uint8_t flags = (state.turning ? 1 : 0) | (state.turn_direction < 0 ? 0x80 : 0);
  common::ByteWriter w;
  w.Put<char>('M');
  w.Put<char>('S');
  w.Put<uint8_t>(kVersion);
  w.Put<uint8_t>(static_cast<uint8_t>(owner.kind));
  w.Put<uint8_t>(flags);
  w.Put<uint8_t>(static_cast<uint8_t>(state.recovery));
  w.Put<int16_t>(state.cycles_left);
  w.Put<uint32_t>(state.cycle);
  w.Put<uint32_t>(owner.model);
  w.Put<uint32_t>(common::Crc32c(w.bytes().data(), w.bytes().size()));
  return std::move(w.bytes());
}

absl::StatusOr<PlannerState> DecodeState(absl::string_view bytes, const StateOwner& owner) {
  PlannerState state;
  if (bytes.empty()) return state;
  if (bytes.size() != kStateSize) {
    return absl::InvalidArgumentError(absl::StrCat("planner_state has ", bytes.size(),
                                                   " bytes; a Mirage state has ", kStateSize,
                                                   " (pass back the bytes the last reply gave)"));
  }
  if (bytes[0] != 'M' || bytes[1] != 'S') {
    return absl::InvalidArgumentError("planner_state is not a Mirage planner state");
  }
  uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + kCrcOffset, sizeof(stored));
  if (stored != common::Crc32c(bytes.data(), kCrcOffset)) {
    return absl::InvalidArgumentError("planner_state is corrupt (checksum mismatch)");
  }
  if (static_cast<uint8_t>(bytes[2]) != kVersion) {
    return absl::InvalidArgumentError(absl::StrCat("planner_state has format version ",
                                                   static_cast<int>(bytes[2]), "; expected ",
                                                   static_cast<int>(kVersion)));
  }
  if (static_cast<uint8_t>(bytes[3]) != static_cast<uint8_t>(owner.kind)) {
    return absl::InvalidArgumentError(
        absl::StrCat("planner_state was written by another kind of planner, not this ",
                     owner.kind == StateKind::kLfh ? "LfH" : "HLSD",
                     " one: start a new session with empty state"));
  }
  uint32_t model = 0;
  std::memcpy(&model, bytes.data() + 12, sizeof(model));
  if (model != owner.model) {
    return absl::InvalidArgumentError(
        absl::StrCat("planner_state was written for another model, not '", owner.model_name,
                     "': start a new session with empty state"));
  }
  const auto flags = static_cast<uint8_t>(bytes[4]);
  const auto recovery = static_cast<uint8_t>(bytes[5]);
  if ((flags & 0x7E) != 0 || recovery > 2) {
    return absl::InvalidArgumentError("planner_state has a field out of range");
  }
  common::ByteReader r(bytes.substr(6));
  int16_t cycles_left = 0;
  uint32_t cycle = 0;
  if (absl::Status s = r.Get(&cycles_left, "cycles_left"); !s.ok()) return s;
  if (absl::Status s = r.Get(&cycle, "cycle"); !s.ok()) return s;
  if (cycles_left < 0) return absl::InvalidArgumentError("planner_state has a field out of range");
  state.turning = (flags & 1) != 0;
  state.turn_direction = (flags & 0x80) != 0 ? -1 : 1;
  state.recovery = static_cast<PlannerState::Recovery>(recovery);
  state.cycles_left = cycles_left;
  state.cycle = cycle;
  return state;
}

}  // namespace mirage::planning
