#include "core/planning/planner_state.h"

#include <gtest/gtest.h>

namespace mirage::planning {
namespace {

const StateOwner kLfh10(StateKind::kLfh, "lfh-1.0");
const StateOwner kHlsd10(StateKind::kHlsd, "hlsd-1.0");

TEST(PlannerStateTest, RoundTripsEveryField) {
  PlannerState s;
  s.turning = true;
  s.recovery = PlannerState::Recovery::kBackUp;
  s.cycles_left = 7;
  s.turn_direction = -1;
  s.cycle = 123456;
  const std::string bytes = EncodeState(s, kLfh10);
  ASSERT_EQ(bytes.size(), 20u);
  absl::StatusOr<PlannerState> back = DecodeState(bytes, kLfh10);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE(back->turning);
  EXPECT_EQ(back->recovery, PlannerState::Recovery::kBackUp);
  EXPECT_EQ(back->cycles_left, 7);
  EXPECT_EQ(back->turn_direction, -1);
  EXPECT_EQ(back->cycle, 123456u);
}

TEST(PlannerStateTest, EmptyBytesStartASession) {
  absl::StatusOr<PlannerState> s = DecodeState("", kHlsd10);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->turning);
  EXPECT_EQ(s->recovery, PlannerState::Recovery::kNone);
  EXPECT_EQ(s->cycle, 0u);
}

TEST(PlannerStateTest, RefusesAnotherPlannersState) {
  const std::string bytes = EncodeState(PlannerState{}, kHlsd10);
  const absl::Status s = DecodeState(bytes, kLfh10).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("another kind of planner"), std::string::npos) << s.message();
}

// A state is tied to the model that wrote it (issue 14: lfh-0.4's state was accepted by
// lfh-1.0), by name: the same model name accepts it, whatever else differs.
TEST(PlannerStateTest, RefusesAnotherModelsStateOfTheSameKind) {
  PlannerState st;
  st.turning = true;
  const std::string bytes = EncodeState(st, StateOwner(StateKind::kLfh, "lfh-0.4"));
  const absl::Status s = DecodeState(bytes, kLfh10).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("another model, not 'lfh-1.0'"), std::string::npos) << s.message();
  const absl::StatusOr<PlannerState> same =
      DecodeState(bytes, StateOwner(StateKind::kLfh, "lfh-0.4"));
  ASSERT_TRUE(same.ok()) << same.status();
  EXPECT_TRUE(same->turning);
}

// The previous format (16 bytes, version 1) is refused with a message, not misread.
TEST(PlannerStateTest, RefusesTheVersionOneFormat) {
  const std::string v2 = EncodeState(PlannerState{}, kLfh10);
  const absl::Status s = DecodeState(v2.substr(0, 16), kLfh10).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("has 16 bytes"), std::string::npos) << s.message();
}

TEST(PlannerStateTest, RefusesEveryFlippedByteAndEveryTruncation) {
  PlannerState st;
  st.cycle = 99;
  const std::string good = EncodeState(st, kLfh10);
  for (size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      EXPECT_FALSE(DecodeState(bad, kLfh10).ok()) << "byte " << i << " bit " << bit;
    }
  }
  for (size_t n = 1; n < good.size(); ++n) {
    EXPECT_FALSE(DecodeState(good.substr(0, n), kLfh10).ok()) << n;
  }
  EXPECT_FALSE(DecodeState(good + "x", kLfh10).ok());
  EXPECT_FALSE(DecodeState("not a state at all", kLfh10).ok());
}

}  // namespace
}  // namespace mirage::planning
