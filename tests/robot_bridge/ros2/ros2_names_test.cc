// ROS 2's names on the wire: topics as rmw_cyclonedds and rmw_fastrtps map them ("rt" + the
// fully qualified name), namespaces, and the domain from ROS_DOMAIN_ID.
#include "robot_bridge/ros2/ros2_names.h"

#include <gtest/gtest.h>

#include <string>

namespace mirage::robot_bridge::ros2 {
namespace {

TEST(Ros2NamesTest, TopicsAreRtAndTheFullyQualifiedName) {
  EXPECT_EQ(*DdsTopicName("/scan"), "rt/scan");
  EXPECT_EQ(*DdsTopicName("scan"), "rt/scan");
  EXPECT_EQ(*DdsTopicName("cmd_vel", "/jackal"), "rt/jackal/cmd_vel");
  EXPECT_EQ(*DdsTopicName("sensors/lidar2d_0/scan", "/a/b"), "rt/a/b/sensors/lidar2d_0/scan");
  EXPECT_EQ(*DdsTopicName("/goal_pose", "/jackal"), "rt/goal_pose") << "absolute stays";
  EXPECT_EQ(*FullyQualifiedName("odom", "/"), "/odom");
}

TEST(Ros2NamesTest, NamesRos2RefusesAreRefused) {
  for (const char* bad :
       {"", "/", "scan/", "//scan", "a//b", "1scan", "~/scan", "sc an", "s-c", "/scan/"}) {
    absl::StatusOr<std::string> t = DdsTopicName(bad);
    EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument) << "'" << bad << "'";
  }
  for (const char* bad_ns : {"", "jackal", "/jackal/", "/9"}) {
    EXPECT_FALSE(DdsTopicName("scan", bad_ns).ok()) << "'" << bad_ns << "'";
  }
  EXPECT_NE(DdsTopicName("a//b").status().message().find("'a//b'"), std::string::npos);
}

TEST(Ros2NamesTest, TheDomainIsTheOptionElseRosDomainIdElseZero) {
  EXPECT_EQ(*DomainId(-1, nullptr), 0u);
  EXPECT_EQ(*DomainId(-1, ""), 0u);
  EXPECT_EQ(*DomainId(-1, "42"), 42u);
  EXPECT_EQ(*DomainId(7, "42"), 7u) << "the option wins";
  EXPECT_EQ(*DomainId(232, nullptr), 232u);
  for (const char* bad : {"233", "-1", "x", "4 2", "1e3"}) {
    EXPECT_EQ(DomainId(-1, bad).status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
  EXPECT_FALSE(DomainId(233, nullptr).ok());
}

}  // namespace
}  // namespace mirage::robot_bridge::ros2
