// The robot's schedule of command horizons: late, lost, stale and reordered answers.
#include "core/remote/command_schedule.h"

#include <gtest/gtest.h>

#include <vector>

namespace mirage::remote {
namespace {

// A horizon of 'n' steps whose step k is (v0 + k, 0): each step is recognisable.
std::vector<robot::Twist> Horizon(double v0, int n) {
  std::vector<robot::Twist> h;
  for (int k = 0; k < n; ++k) h.push_back({v0 + k, 0.0});
  return h;
}

TEST(CommandScheduleTest, NothingToPlayBeforeTheFirstAnswer) {
  CommandSchedule s;
  EXPECT_FALSE(s.CommandAt(0.0).has_value());
  EXPECT_EQ(s.newest_request(), 0u);
}

TEST(CommandScheduleTest, PlaysTheStepThatFitsTheAnswersAge) {
  CommandSchedule s;
  ASSERT_TRUE(s.Accept(1, 1.0, 0.05, Horizon(10, 4), 0.9));
  EXPECT_FALSE(s.CommandAt(0.99).has_value());  // not applying yet
  EXPECT_EQ(s.CommandAt(1.0)->v, 10);
  EXPECT_EQ(s.CommandAt(1.049)->v, 10);
  EXPECT_EQ(s.CommandAt(1.07)->v, 11);  // a late answer starts at the step of its age
  EXPECT_EQ(s.CommandAt(1.19)->v, 13);
}

TEST(CommandScheduleTest, ALostAnswerIsRiddenOutOnTheHorizonThenTheRobotStops) {
  CommandSchedule s;
  ASSERT_TRUE(s.Accept(1, 0.0, 0.05, Horizon(1, 5), 0.0));
  // The answers to requests 2, 3, ... never come: the horizon goes on to its end.
  EXPECT_EQ(s.CommandAt(0.12)->v, 3);
  EXPECT_EQ(s.CommandAt(0.2499)->v, 5);
  EXPECT_FALSE(s.CommandAt(0.25).has_value());  // past the horizon: stop
  EXPECT_FALSE(s.CommandAt(10.0).has_value());
  EXPECT_DOUBLE_EQ(s.EndsAt(), 0.25);
}

TEST(CommandScheduleTest, AnAnswerWhoseHorizonHasEndedIsDropped) {
  CommandSchedule s;
  EXPECT_FALSE(s.Accept(1, 0.0, 0.05, Horizon(1, 4), 0.2));  // ended at 0.2
  EXPECT_FALSE(s.CommandAt(0.1).has_value());
  EXPECT_EQ(s.newest_request(), 0u);
  EXPECT_TRUE(s.Accept(1, 0.0, 0.05, Horizon(1, 4), 0.19));
}

TEST(CommandScheduleTest, ReorderedAnswersNeverMoveTheRobotBackInTime) {
  CommandSchedule s;
  ASSERT_TRUE(s.Accept(2, 0.10, 0.05, Horizon(20, 4), 0.05));
  // The answer to request 1 arrives after request 2's: older, so dropped.
  EXPECT_FALSE(s.Accept(1, 0.05, 0.05, Horizon(10, 4), 0.06));
  EXPECT_FALSE(s.Accept(2, 0.05, 0.05, Horizon(10, 4), 0.06));  // a duplicate too
  EXPECT_EQ(s.CommandAt(0.12)->v, 20);
  EXPECT_EQ(s.newest_request(), 2u);
}

TEST(CommandScheduleTest, ANewHorizonReplacesTheOldFromItsStartOn) {
  CommandSchedule s;
  ASSERT_TRUE(s.Accept(1, 0.0, 0.05, Horizon(10, 6), 0.0));
  ASSERT_TRUE(s.Accept(2, 0.12, 0.05, Horizon(20, 6), 0.05));
  EXPECT_EQ(s.CommandAt(0.05)->v, 11);   // the old one until the new applies
  EXPECT_EQ(s.CommandAt(0.119)->v, 12);  // its step 2, cut short at 0.12
  EXPECT_EQ(s.CommandAt(0.12)->v, 20);
  EXPECT_EQ(s.CommandAt(0.40)->v, 25);
  EXPECT_FALSE(s.CommandAt(0.43).has_value());
  // An answer that applies earlier than the current one's start replaces it entirely.
  ASSERT_TRUE(s.Accept(3, 0.10, 0.05, Horizon(30, 2), 0.06));
  EXPECT_EQ(s.CommandAt(0.16)->v, 31);
  EXPECT_FALSE(s.CommandAt(0.21).has_value());
}

TEST(CommandScheduleTest, TheStateAfterAStepIsThatOfTheHorizonPlayingIt) {
  CommandSchedule s;
  ASSERT_TRUE(s.Accept(1, 0.0, 0.05, Horizon(10, 3), 0.0, {"a0", "a1", "a2"}));
  ASSERT_TRUE(s.Accept(2, 0.10, 0.05, Horizon(20, 3), 0.05, {"b0", "b1", "b2"}));
  EXPECT_EQ(s.StateAfter(0.0), "a0");
  EXPECT_EQ(s.StateAfter(0.07), "a1");
  EXPECT_EQ(s.StateAfter(0.10), "b0");  // the new horizon from its start on
  EXPECT_EQ(s.StateAfter(0.24), "b2");
  EXPECT_FALSE(s.StateAfter(0.25).has_value());  // past the last step
  EXPECT_FALSE(s.StateAfter(-0.01).has_value());
  // A horizon without states (or not one a step) says nothing.
  ASSERT_TRUE(s.Accept(3, 0.30, 0.05, Horizon(30, 2), 0.25, {"c0"}));
  EXPECT_FALSE(s.StateAfter(0.30).has_value());
  EXPECT_EQ(s.CommandAt(0.30)->v, 30);
}

TEST(CommandScheduleTest, BetweenListsWhatTheRobotWillDoWithItsGaps) {
  CommandSchedule s;
  ASSERT_TRUE(s.Accept(1, 0.1, 0.05, Horizon(1, 2), 0.0));
  // 0 .. 0.1: nothing (zero); 0.1 .. 0.15: v 1; 0.15 .. 0.2: v 2; 0.2 .. 0.3: nothing.
  const std::vector<TimedCommand> c = s.Between(0.0, 0.3);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].cmd.v, 0);
  EXPECT_NEAR(c[0].duration_s, 0.1, 1e-12);
  EXPECT_EQ(c[1].cmd.v, 1);
  EXPECT_NEAR(c[1].duration_s, 0.05, 1e-12);
  EXPECT_EQ(c[2].cmd.v, 2);
  EXPECT_EQ(c[3].cmd.v, 0);
  EXPECT_NEAR(TotalDuration(c), 0.3, 1e-12);
  // From the middle of a step: only the rest of it.
  const std::vector<TimedCommand> mid = s.Between(0.125, 0.15);
  ASSERT_EQ(mid.size(), 1u);
  EXPECT_NEAR(mid[0].duration_s, 0.025, 1e-12);
  EXPECT_TRUE(s.Between(0.3, 0.3).empty());
}

TEST(CommandScheduleTest, ForgetAndClearKeepTheNumbering) {
  CommandSchedule s;
  for (uint64_t r = 1; r <= 1000; ++r) {
    const double t = 0.05 * static_cast<double>(r);
    ASSERT_TRUE(s.Accept(r, t, 0.05, Horizon(1, 4), t));
    s.Forget(t);
  }
  EXPECT_EQ(s.CommandAt(50.0)->v, 1);
  s.Clear();
  EXPECT_FALSE(s.CommandAt(50.0).has_value());
  EXPECT_FALSE(s.Accept(999, 51.0, 0.05, Horizon(1, 4), 51.0));  // still older than 1000
  EXPECT_TRUE(s.Accept(1001, 51.0, 0.05, Horizon(1, 4), 51.0));
}

}  // namespace
}  // namespace mirage::remote
