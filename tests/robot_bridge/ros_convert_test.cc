#include "robot_bridge/ros/ros_convert.h"

#include <cmath>
#include <limits>
#include <vector>

#include "gtest/gtest.h"

namespace mirage::robot_bridge {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A LaserScan as a driver fills it: float angles computed from double ones.
sensor_msgs::LaserScan Message(int beams, double angle_min, double angle_max) {
  sensor_msgs::LaserScan msg;
  msg.angle_min = static_cast<float>(angle_min);
  msg.angle_max = static_cast<float>(angle_max);
  msg.angle_increment = static_cast<float>((angle_max - angle_min) / (beams - 1));
  msg.range_min = 0.1f;
  msg.range_max = 30.0f;
  msg.ranges.assign(beams, 1.0f);
  return msg;
}

TEST(ScanFromMessageTest, Ust10lxLayoutMatchesTheMessageAngles) {
  const geometry::LidarSpec ust = geometry::LidarSpec::Ust10lx(30.0);
  const sensor_msgs::LaserScan msg = Message(720, ust.angle_min, ust.AngleMax());
  const geometry::Pose2 mount{0.12, -0.01, 0.05};
  planning::Scan scan;
  ASSERT_TRUE(ScanFromMessage(msg, mount, &scan).ok());
  EXPECT_EQ(scan.layout.beams, 720);
  // Both ends are the message's own float angles, exactly.
  EXPECT_EQ(scan.layout.angle_min, static_cast<double>(msg.angle_min));
  EXPECT_NEAR(scan.layout.AngleMax(), static_cast<double>(msg.angle_max), 1e-12);
  // Every beam is where the message says (angle_min + i * angle_increment in float terms).
  for (int i = 0; i < 720; ++i) {
    const double msg_angle = static_cast<double>(msg.angle_min) + i * double{msg.angle_increment};
    EXPECT_NEAR(scan.layout.BeamAngle(i), msg_angle, 1e-6) << i;
    EXPECT_NEAR(scan.layout.BeamAngle(i), ust.BeamAngle(i), 1e-6) << i;
  }
  EXPECT_EQ(scan.layout.range_min, double{msg.range_min});
  EXPECT_EQ(scan.layout.range_max, double{msg.range_max});
  EXPECT_EQ(scan.layout.mount.x, mount.x);
  EXPECT_EQ(scan.layout.mount.y, mount.y);
  EXPECT_EQ(scan.layout.mount.yaw, mount.yaw);
  EXPECT_FALSE(scan.layout.IsMirrorSymmetric(1e-6));  // the mount has y and yaw
  EXPECT_EQ(scan.ranges.size(), 720u);
}

TEST(ScanFromMessageTest, FullCircleStretchedByFloatRoundingIsKept) {
  // float(pi) > pi: the span from float(-pi) to float(pi) is a little over 2 pi.
  const sensor_msgs::LaserScan msg = Message(361, -M_PI, M_PI);
  ASSERT_GT(double{msg.angle_max} - double{msg.angle_min}, 2.0 * M_PI);
  planning::Scan scan;
  ASSERT_TRUE(ScanFromMessage(msg, {}, &scan).ok());
  EXPECT_LE(scan.layout.angle_increment * 360, 2.0 * M_PI + 1e-12);
  EXPECT_TRUE(scan.layout.Validate().ok());
}

TEST(ScanFromMessageTest, InconsistentAngleMaxKeepsTheIncrement) {
  // A driver that reports angle_max one increment beyond the last beam.
  sensor_msgs::LaserScan msg = Message(360, -M_PI, M_PI - 2.0 * M_PI / 360.0);
  msg.angle_max = static_cast<float>(M_PI);
  msg.angle_increment = static_cast<float>(2.0 * M_PI / 360.0);
  planning::Scan scan;
  ASSERT_TRUE(ScanFromMessage(msg, {}, &scan).ok());
  EXPECT_EQ(scan.layout.angle_increment, double{msg.angle_increment});
  EXPECT_EQ(scan.layout.beams, 360);
}

TEST(ScanFromMessageTest, ClockwiseScanIsReversed) {
  sensor_msgs::LaserScan msg = Message(5, 1.0, -1.0);  // 1.0, 0.5, ..., -1.0
  msg.ranges = {1.0f, 2.0f, 3.0f, 4.0f, 5.0f};
  planning::Scan scan;
  ASSERT_TRUE(ScanFromMessage(msg, {}, &scan).ok());
  EXPECT_NEAR(scan.layout.angle_min, -1.0, 1e-7);
  EXPECT_NEAR(scan.layout.angle_increment, 0.5, 1e-7);
  EXPECT_EQ(scan.ranges, (std::vector<float>{5.0f, 4.0f, 3.0f, 2.0f, 1.0f}));
}

TEST(ScanFromMessageTest, Rep117SpecialValues) {
  sensor_msgs::LaserScan msg = Message(6, -0.5, 0.5);
  msg.ranges = {std::nanf(""), -kInf, kInf, -0.3f, 0.05f, 40.0f};
  planning::Scan scan;
  ASSERT_TRUE(ScanFromMessage(msg, {}, &scan).ok());
  EXPECT_EQ(scan.ranges[0], kInf);           // invalid: no return
  EXPECT_EQ(scan.ranges[1], msg.range_min);  // too close: as near as the sensor sees
  EXPECT_EQ(scan.ranges[2], kInf);           // no return
  EXPECT_EQ(scan.ranges[3], kInf);           // negative: invalid
  EXPECT_EQ(scan.ranges[4], 0.05f);          // below range_min: kept (Scan conventions)
  EXPECT_EQ(scan.ranges[5], 40.0f);          // above range_max: kept
  planning::PlanInput input;
  input.scan = scan;
  EXPECT_TRUE(planning::ValidatePlanInput(input).ok());
}

TEST(ScanFromMessageTest, RefusesUnusableMessages) {
  planning::Scan scan;
  sensor_msgs::LaserScan empty = Message(2, -1.0, 1.0);
  empty.ranges.clear();
  EXPECT_EQ(ScanFromMessage(empty, {}, &scan).code(), absl::StatusCode::kInvalidArgument);
  sensor_msgs::LaserScan zero = Message(3, -1.0, 1.0);
  zero.angle_increment = 0.0f;
  zero.angle_max = zero.angle_min;
  EXPECT_EQ(ScanFromMessage(zero, {}, &scan).code(), absl::StatusCode::kInvalidArgument);
  sensor_msgs::LaserScan nan = Message(3, -1.0, 1.0);
  nan.angle_min = std::nanf("");
  EXPECT_EQ(ScanFromMessage(nan, {}, &scan).code(), absl::StatusCode::kInvalidArgument);
  sensor_msgs::LaserScan limits = Message(3, -1.0, 1.0);
  limits.range_max = limits.range_min;
  EXPECT_EQ(ScanFromMessage(limits, {}, &scan).code(), absl::StatusCode::kInvalidArgument);
  sensor_msgs::LaserScan wide = Message(100, 0.0, 4.0 * M_PI);  // twice round
  EXPECT_EQ(ScanFromMessage(wide, {}, &scan).code(), absl::StatusCode::kInvalidArgument);
}

TEST(ScanToMessageTest, RoundTripKeepsTheLayout) {
  const geometry::LidarSpec ust = geometry::LidarSpec::Ust10lx(30.0);
  std::vector<float> ranges(720, 2.5f);
  ranges[7] = kInf;
  sensor_msgs::LaserScan msg;
  ScanToMessage(ust, ranges, &msg);
  EXPECT_EQ(msg.ranges.size(), 720u);
  EXPECT_EQ(msg.angle_max, static_cast<float>(ust.AngleMax()));
  planning::Scan back;
  ASSERT_TRUE(ScanFromMessage(msg, {}, &back).ok());
  EXPECT_EQ(back.layout.beams, ust.beams);
  EXPECT_NEAR(back.layout.angle_min, ust.angle_min, 1e-7);
  EXPECT_NEAR(back.layout.angle_increment * 719, ust.angle_increment * 719, 1e-6);
  EXPECT_EQ(back.ranges, ranges);
}

TEST(OdometryFromMessageTest, PoseAndVelocity) {
  nav_msgs::Odometry msg;
  msg.pose.pose.position.x = 1.5;
  msg.pose.pose.position.y = -2.0;
  msg.pose.pose.orientation = QuaternionFromYaw(2.5);
  msg.twist.twist.linear.x = 0.7;
  msg.twist.twist.linear.y = 9.0;  // a unicycle has none: ignored
  msg.twist.twist.angular.z = -0.3;
  geometry::Pose2 pose;
  robot::Twist velocity;
  ASSERT_TRUE(OdometryFromMessage(msg, &pose, &velocity).ok());
  EXPECT_EQ(pose.x, 1.5);
  EXPECT_EQ(pose.y, -2.0);
  EXPECT_NEAR(pose.yaw, 2.5, 1e-12);
  EXPECT_EQ(velocity.v, 0.7);
  EXPECT_EQ(velocity.w, -0.3);

  msg.pose.pose.orientation = {};
  msg.pose.pose.orientation.w = 0.0;
  EXPECT_EQ(OdometryFromMessage(msg, &pose, &velocity).code(), absl::StatusCode::kInvalidArgument);
  msg.pose.pose.orientation = QuaternionFromYaw(0.0);
  msg.pose.pose.position.x = std::nan("");
  EXPECT_EQ(OdometryFromMessage(msg, &pose, &velocity).code(), absl::StatusCode::kInvalidArgument);
}

TEST(QuaternionTest, YawRoundTripAndUnnormalised) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.4, 1.57, 3.1}) {
    EXPECT_NEAR(YawFromQuaternion(QuaternionFromYaw(yaw)), yaw, 1e-12) << yaw;
    geometry_msgs::Quaternion q = QuaternionFromYaw(yaw);
    q.z *= 3.0;
    q.w *= 3.0;
    EXPECT_NEAR(YawFromQuaternion(q), yaw, 1e-12) << yaw;
  }
  // A rotation with roll and pitch: its heading (yaw of the rotated x axis projected).
  geometry_msgs::Quaternion tilted;  // 90 degrees about x, then yaw 0: heading 0
  tilted.x = std::sqrt(0.5);
  tilted.w = std::sqrt(0.5);
  EXPECT_NEAR(YawFromQuaternion(tilted), 0.0, 1e-12);
}

TEST(SameFrameTest, LeadingSlashIgnored) {
  EXPECT_TRUE(SameFrame("odom", "odom"));
  EXPECT_TRUE(SameFrame("/odom", "odom"));
  EXPECT_TRUE(SameFrame("odom", "/odom"));
  EXPECT_FALSE(SameFrame("map", "odom"));
  EXPECT_FALSE(SameFrame("", "odom"));
}

}  // namespace
}  // namespace mirage::robot_bridge
