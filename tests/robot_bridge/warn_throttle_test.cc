#include "robot_bridge/warn_throttle.h"

#include <gtest/gtest.h>

namespace mirage::robot_bridge {
namespace {

TEST(WarnThrottleTest, OnePerKindPerPeriodAndTheHeldBackAreCounted) {
  WarnThrottle throttle(2, 5.0);
  int64_t held = -1;
  EXPECT_TRUE(throttle.Admit(0, 100.0, &held));
  EXPECT_EQ(held, 0);
  EXPECT_FALSE(throttle.Admit(0, 101.0, &held));
  EXPECT_FALSE(throttle.Admit(0, 104.9, &held));
  EXPECT_TRUE(throttle.Admit(1, 104.9, &held));  // another kind is not held back
  EXPECT_EQ(held, 0);
  EXPECT_TRUE(throttle.Admit(0, 105.0, &held));
  EXPECT_EQ(held, 2);  // the two between
  EXPECT_FALSE(throttle.Admit(0, 106.0, &held));
  EXPECT_TRUE(throttle.Admit(0, 200.0, &held));
  EXPECT_EQ(held, 1);
}

TEST(WarnThrottleTest, TheFirstWarningAtTimeZeroIsLogged) {
  WarnThrottle throttle(1);
  int64_t held = -1;
  EXPECT_TRUE(throttle.Admit(0, 0.0, &held));
  EXPECT_FALSE(throttle.Admit(0, 0.0, &held));
}

}  // namespace
}  // namespace mirage::robot_bridge
