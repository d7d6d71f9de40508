#include "core/remote/auto_switch.h"

#include <gtest/gtest.h>

namespace mirage::remote {
namespace {

TEST(AutoSwitchTest, AFastLinkStaysOnTheOldOne) {
  AutoSwitch s(0.04);
  for (int i = 0; i < 100; ++i) s.OnAnswer(0.01);
  EXPECT_FALSE(s.Predictive());
}

TEST(AutoSwitchTest, ASlowRoundTripSwitchesAfterEnoughAnswersAndStays) {
  AutoSwitch s(0.04);
  for (int i = 0; i < AutoSwitch::kMinAnswers - 1; ++i) {
    s.OnAnswer(i % 3 == 0 ? 0.039 : 0.02);  // within the deadline: no miss
    EXPECT_FALSE(s.Predictive()) << i;
  }
  AutoSwitch slow(0.04);
  for (int i = 0; i < AutoSwitch::kMinAnswers; ++i) slow.OnAnswer(i % 2 == 0 ? 0.039 : 0.01);
  EXPECT_TRUE(slow.Predictive()) << "mean + 2 deviations past 40 ms";
  for (int i = 0; i < 100; ++i) slow.OnAnswer(0.001);
  EXPECT_TRUE(slow.Predictive()) << "for good";
}

TEST(AutoSwitchTest, ThreeMissesInARowSwitch) {
  AutoSwitch s(0.04);
  s.OnMiss(0.04);
  s.OnMiss(0.0);
  s.OnAnswer(0.01);  // the run is broken
  s.OnMiss(0.04);
  s.OnAnswer(0.05);  // late: a miss too
  EXPECT_FALSE(s.Predictive());
  s.OnMiss(0.0);
  EXPECT_TRUE(s.Predictive());
}

}  // namespace
}  // namespace mirage::remote
