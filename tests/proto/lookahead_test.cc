// The lookahead and horizon fields of PlanRequest / PlanResponse and their core types.
#include "proto/convert/lookahead.h"

#include <gtest/gtest.h>

#include <limits>

namespace mirage::proto_convert {
namespace {

TEST(LookaheadConvertTest, RoundTripsEveryField) {
  remote::Lookahead in;
  in.in_flight = {{{0.5, -0.25}, 0.05}, {{1.0, 0.0}, 0.125}};
  in.steps = 7;
  in.period_s = 0.1;
  v1::Lookahead proto;
  ToLookaheadProto(in, &proto);
  const remote::Lookahead out = ToLookahead(proto);
  ASSERT_EQ(out.in_flight.size(), 2u);
  EXPECT_EQ(out.in_flight[0].cmd.v, 0.5);
  EXPECT_EQ(out.in_flight[0].cmd.w, -0.25);
  EXPECT_EQ(out.in_flight[1].duration_s, 0.125);
  EXPECT_EQ(out.steps, 7);
  EXPECT_EQ(out.period_s, 0.1);
  // A reused message keeps no old command.
  ToLookaheadProto(remote::Lookahead{}, &proto);
  EXPECT_EQ(proto.in_flight_size(), 0);
}

TEST(LookaheadConvertTest, ZerosAreTheDocumentedDefaults) {
  const remote::Lookahead out = ToLookahead(v1::Lookahead{});
  EXPECT_EQ(out.steps, 1);
  EXPECT_EQ(out.period_s, 0.05);
  EXPECT_TRUE(out.in_flight.empty());
  EXPECT_TRUE(remote::ValidateLookahead(out).ok());
}

TEST(LookaheadConvertTest, HugeStepCountsStayInvalidRatherThanWrapping) {
  v1::Lookahead proto;
  proto.set_horizon_steps(std::numeric_limits<uint32_t>::max());
  const remote::Lookahead out = ToLookahead(proto);
  EXPECT_GT(out.steps, remote::kMaxHorizonSteps);
  EXPECT_EQ(remote::ValidateLookahead(out).code(), absl::StatusCode::kInvalidArgument);
}

TEST(LookaheadConvertTest, HorizonAndPredictedPoseRoundTrip) {
  remote::PlanAheadOutput out;
  out.horizon = {{0.5, 0.1}, {0.6, 0.0}, {0.0, 0.0}};
  out.predicted.pose = {0.1, -0.02, 0.05};
  v1::PlanResponse response;
  response.mutable_cmd()->set_v(0.5);
  ToHorizon(out, &response);
  ASSERT_EQ(response.horizon_size(), 3);
  EXPECT_EQ(response.predicted_pose().yaw(), 0.05);
  const std::vector<robot::Twist> back = FromHorizon(response);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].v, 0.6);
  // No horizon (a server or mode without one): the command alone.
  v1::PlanResponse plain;
  plain.mutable_cmd()->set_v(0.3);
  ASSERT_EQ(FromHorizon(plain).size(), 1u);
  EXPECT_EQ(FromHorizon(plain)[0].v, 0.3);
}

}  // namespace
}  // namespace mirage::proto_convert
