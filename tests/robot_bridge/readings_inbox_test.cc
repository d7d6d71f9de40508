#include "robot_bridge/readings_inbox.h"

#include <gtest/gtest.h>

#include <string>

namespace mirage::robot_bridge {
namespace {

using Inbox = ReadingsInbox<std::string>;

TEST(ReadingsInboxTest, AScanIsSwappedInAndTheOldBufferComesBack) {
  Inbox inbox;
  EXPECT_FALSE(inbox.LatestScan().has_value());
  planning::Scan scan;
  scan.ranges = {1.0f, 2.0f};
  inbox.PutScan(3.5, &scan);
  EXPECT_TRUE(scan.ranges.empty());  // the inbox's previous (empty) buffer
  ASSERT_TRUE(inbox.LatestScan().has_value());
  EXPECT_EQ(inbox.LatestScan()->stamp, 3.5);
  EXPECT_EQ(inbox.LatestScan()->scan.ranges, (std::vector<float>{1.0f, 2.0f}));
  scan.ranges = {4.0f};
  inbox.PutScan(4.0, &scan);
  EXPECT_EQ(scan.ranges, (std::vector<float>{1.0f, 2.0f}));
  EXPECT_EQ(inbox.stats().scans, 2);
}

TEST(ReadingsInboxTest, EachGoalIsReportedOnceAndOnlyTheEightNewestCanBe) {
  Inbox inbox;
  for (int i = 1; i <= 10; ++i) {
    EXPECT_EQ(inbox.PutGoal({1.0 * i, 0.0}, "goal " + std::to_string(i)), static_cast<uint64_t>(i));
  }
  EXPECT_EQ(inbox.LatestGoal()->sequence, 10u);
  EXPECT_EQ(inbox.LatestGoal()->goal.x, 10.0);
  std::string msg;
  EXPECT_EQ(inbox.GoalToReport(2, &msg), Inbox::Report::kUnknown);   // fell out of the 8
  EXPECT_EQ(inbox.GoalToReport(11, &msg), Inbox::Report::kUnknown);  // never received
  EXPECT_EQ(inbox.GoalToReport(5, &msg), Inbox::Report::kPublish);
  EXPECT_EQ(msg, "goal 5");
  EXPECT_EQ(inbox.GoalToReport(5, &msg), Inbox::Report::kAlready);
  EXPECT_EQ(inbox.GoalToReport(4, &msg), Inbox::Report::kAlready);  // older than one reported
  EXPECT_EQ(inbox.GoalToReport(10, &msg), Inbox::Report::kPublish);
  EXPECT_EQ(msg, "goal 10");
  EXPECT_EQ(inbox.stats().goals, 10);
  EXPECT_EQ(inbox.stats().goals_reported, 2);
}

TEST(ReadingsInboxTest, CountsAreKeptPerKind) {
  Inbox inbox;
  inbox.Count(&BackendStats::dropped_scans);
  inbox.Count(&BackendStats::dropped_scans);
  inbox.Count(&BackendStats::duplicate_goals);
  inbox.PutOdometry({1.0, {2.0, 3.0, 0.5}, {0.4, 0.1}});
  const BackendStats s = inbox.stats();
  EXPECT_EQ(s.dropped_scans, 2);
  EXPECT_EQ(s.duplicate_goals, 1);
  EXPECT_EQ(s.odometry, 1);
  EXPECT_EQ(s.scans, 0);
  EXPECT_EQ(inbox.LatestOdometry()->pose.y, 3.0);
}

}  // namespace
}  // namespace mirage::robot_bridge
