// ROS 2 messages (Cyclone DDS's generated types) <-> the core's types: the same float-exact
// beam angles and REP 117 values as the ROS 1 backend (both go through ScanFromFields), the
// odometry, the command.
#include "robot_bridge/ros2/ros2_convert.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "core/geometry/lidar_spec.h"

namespace mirage::robot_bridge::ros2 {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A LaserScan as a driver fills it (float angles computed from double ones) over 'ranges'.
sensor_msgs_msg_dds__LaserScan_ Message(std::vector<float>* ranges, double angle_min,
                                        double angle_max) {
  sensor_msgs_msg_dds__LaserScan_ msg{};
  const size_t beams = ranges->size();
  msg.angle_min = static_cast<float>(angle_min);
  msg.angle_max = static_cast<float>(angle_max);
  msg.angle_increment =
      static_cast<float>((angle_max - angle_min) / static_cast<double>(beams - 1));
  msg.range_min = 0.1f;
  msg.range_max = 30.0f;
  msg.ranges._buffer = ranges->data();
  msg.ranges._length = msg.ranges._maximum = static_cast<uint32_t>(beams);
  return msg;
}

TEST(Ros2ConvertTest, Ust10lxLayoutMatchesTheMessageAnglesAsInRos1) {
  const geometry::LidarSpec ust = geometry::LidarSpec::Ust10lx(30.0);
  std::vector<float> ranges(720, 1.0f);
  const sensor_msgs_msg_dds__LaserScan_ msg = Message(&ranges, ust.angle_min, ust.AngleMax());
  const geometry::Pose2 mount{0.12, -0.01, 0.05};
  planning::Scan scan;
  ASSERT_TRUE(ScanFromMessage(msg, mount, &scan).ok());
  EXPECT_EQ(scan.layout.beams, 720);
  EXPECT_EQ(scan.layout.angle_min, static_cast<double>(msg.angle_min));  // exactly
  EXPECT_NEAR(scan.layout.AngleMax(), static_cast<double>(msg.angle_max), 1e-12);
  for (int i = 0; i < 720; ++i) {
    EXPECT_NEAR(scan.layout.BeamAngle(i), ust.BeamAngle(i), 1e-6) << i;
  }
  EXPECT_EQ(scan.layout.mount.x, mount.x);
  EXPECT_EQ(scan.layout.mount.yaw, mount.yaw);
  EXPECT_EQ(scan.ranges, ranges);
}

TEST(Ros2ConvertTest, Rep117AndClockwiseScans) {
  std::vector<float> ranges = {std::nanf(""), -kInf, kInf, -0.3f, 0.05f, 40.0f};
  planning::Scan scan;
  ASSERT_TRUE(ScanFromMessage(Message(&ranges, -0.5, 0.5), {}, &scan).ok());
  EXPECT_EQ(scan.ranges, (std::vector<float>{kInf, 0.1f, kInf, kInf, 0.05f, 40.0f}));
  std::vector<float> cw = {1.0f, 2.0f, 3.0f, 4.0f, 5.0f};
  ASSERT_TRUE(ScanFromMessage(Message(&cw, 1.0, -1.0), {}, &scan).ok());
  EXPECT_NEAR(scan.layout.angle_min, -1.0, 1e-7);
  EXPECT_EQ(scan.ranges, (std::vector<float>{5.0f, 4.0f, 3.0f, 2.0f, 1.0f}));
  sensor_msgs_msg_dds__LaserScan_ empty{};
  empty.range_max = 30.0f;
  EXPECT_EQ(ScanFromMessage(empty, {}, &scan).code(), absl::StatusCode::kInvalidArgument);
}

TEST(Ros2ConvertTest, OdometryPoseAndVelocity) {
  nav_msgs_msg_dds__Odometry_ msg{};
  msg.pose.pose.position.x = 1.5;
  msg.pose.pose.position.y = -2.0;
  msg.pose.pose.orientation = QuaternionFromYaw(0.7);
  msg.twist.twist.linear.x = 0.4;
  msg.twist.twist.angular.z = -0.2;
  geometry::Pose2 pose;
  robot::Twist v;
  ASSERT_TRUE(OdometryFromMessage(msg, &pose, &v).ok());
  EXPECT_EQ(pose.x, 1.5);
  EXPECT_EQ(pose.y, -2.0);
  EXPECT_NEAR(pose.yaw, 0.7, 1e-12);
  EXPECT_EQ(v.v, 0.4);
  EXPECT_EQ(v.w, -0.2);
  msg.pose.pose.orientation = {};
  EXPECT_FALSE(OdometryFromMessage(msg, &pose, &v).ok()) << "zero quaternion";
  msg.pose.pose.orientation = QuaternionFromYaw(0.0);
  msg.twist.twist.linear.x = std::nan("");
  EXPECT_FALSE(OdometryFromMessage(msg, &pose, &v).ok());
}

TEST(Ros2ConvertTest, ATwistCarriesVAndWOnly) {
  const geometry_msgs_msg_dds__Twist_ t = TwistMessage({0.5, -0.25});
  EXPECT_EQ(t.linear.x, 0.5);
  EXPECT_EQ(t.angular.z, -0.25);
  EXPECT_EQ(t.linear.y, 0.0);
  EXPECT_EQ(t.linear.z, 0.0);
  EXPECT_EQ(t.angular.x, 0.0);
  EXPECT_EQ(t.angular.y, 0.0);
}

TEST(Ros2ConvertTest, ScanToMessageRoundTripKeepsTheLayoutAndPointsAtTheRanges) {
  const geometry::LidarSpec ust = geometry::LidarSpec::Ust10lx(30.0);
  std::vector<float> ranges(720, 2.5f);
  ranges[7] = kInf;
  sensor_msgs_msg_dds__LaserScan_ msg{};
  ScanToMessage(ust, ranges, &msg);
  EXPECT_EQ(msg.ranges._length, 720u);
  EXPECT_EQ(msg.ranges._buffer, ranges.data());  // not copied
  EXPECT_FALSE(msg.ranges._release);             // and not freed with the message
  EXPECT_EQ(msg.intensities._length, 0u);
  EXPECT_EQ(msg.angle_max, static_cast<float>(ust.AngleMax()));
  planning::Scan back;
  ASSERT_TRUE(ScanFromMessage(msg, {}, &back).ok());
  EXPECT_EQ(back.layout.beams, ust.beams);
  EXPECT_NEAR(back.layout.angle_min, ust.angle_min, 1e-7);
  EXPECT_NEAR(back.layout.angle_increment * 719, ust.angle_increment * 719, 1e-6);
  EXPECT_EQ(back.ranges, ranges);
}

TEST(Ros2ConvertTest, StampNowIsTheWallClock) {
  const double before =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const builtin_interfaces_msg_dds__Time_ t = StampNow();
  const double after =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_LT(t.nanosec, 1000000000u);
  const double stamp = t.sec + 1e-9 * t.nanosec;
  EXPECT_GE(stamp, before - 1e-6);
  EXPECT_LE(stamp, after + 1e-6);
}

}  // namespace
}  // namespace mirage::robot_bridge::ros2
