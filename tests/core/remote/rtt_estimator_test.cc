#include "core/remote/rtt_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mirage::remote {
namespace {

TEST(RttEstimatorTest, TheInitialEstimateUntilTheFirstMeasurement) {
  RttEstimator e(0.3, 2.0);
  EXPECT_DOUBLE_EQ(e.Expected(), 0.3);
  e.Add(0.1);  // RFC 6298: SRTT = R, RTTVAR = R / 2
  EXPECT_DOUBLE_EQ(e.smoothed(), 0.1);
  EXPECT_DOUBLE_EQ(e.deviation(), 0.05);
  EXPECT_DOUBLE_EQ(e.Expected(), 0.2);
}

TEST(RttEstimatorTest, ASteadyLinkConvergesToItsRoundTrip) {
  RttEstimator e;
  for (int i = 0; i < 200; ++i) e.Add(0.08);
  EXPECT_NEAR(e.smoothed(), 0.08, 1e-9);
  EXPECT_LT(e.deviation(), 1e-6);
  EXPECT_NEAR(e.Expected(), 0.08, 1e-5);
}

TEST(RttEstimatorTest, JitterWidensTheMargin) {
  RttEstimator steady, jittery;
  for (int i = 0; i < 200; ++i) {
    steady.Add(0.1);
    jittery.Add(i % 2 == 0 ? 0.07 : 0.13);
  }
  EXPECT_NEAR(jittery.smoothed(), 0.1, 0.01);
  EXPECT_GT(jittery.Expected(), steady.Expected() + 0.05);
}

TEST(RttEstimatorTest, FollowsALongerRoute) {
  RttEstimator e;
  for (int i = 0; i < 50; ++i) e.Add(0.02);
  for (int i = 0; i < 50; ++i) e.Add(0.2);
  EXPECT_NEAR(e.smoothed(), 0.2, 0.002);
}

TEST(RttEstimatorTest, InvalidMeasurementsAreIgnored) {
  RttEstimator e(0.3);
  e.Add(std::nan(""));
  e.Add(-1.0);
  e.Add(INFINITY);
  EXPECT_EQ(e.samples(), 0);
  EXPECT_DOUBLE_EQ(e.Expected(), 0.3);
}

}  // namespace
}  // namespace mirage::remote
