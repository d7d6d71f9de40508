// The ROS 2 messages as Fast DDS serializes them (the test peer's side: the types fastddsgen
// generates from robot_bridge/ros2/idl/ros2_msgs.idl), against the same hand-written XCDR1
// encodings (tests/robot_bridge/ros2/cdr_vectors.h) that ros2_cdr_test.cc checks Cyclone DDS (the
// bridge's side) against: equal bytes both ways is what lets the two talk, as rmw_fastrtps and
// rmw_cyclonedds do. No network: X_PubSubType::serialize / deserialize are what a DataWriter and
// a DataReader call.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdint>
#include <cstring>
#include <string>

#include "ros2_msgs.h"
#include "ros2_msgsPubSubTypes.h"
#include "tests/robot_bridge/ros2/cdr_vectors.h"

namespace mirage::robot_bridge::ros2 {
namespace {

using cdr_vectors::Bytes;
using eprosima::fastdds::dds::TypeSupport;
using eprosima::fastrtps::rtps::SerializedPayload_t;
namespace geometry_msgs = ::geometry_msgs::msg::dds_;
namespace nav_msgs = ::nav_msgs::msg::dds_;
namespace sensor_msgs = ::sensor_msgs::msg::dds_;

// 'msg' as a Fast DDS writer puts it on the wire: the encapsulation header and the payload.
template <typename PubSubType>
Bytes Serialize(typename PubSubType::type msg) {
  PubSubType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

// The message a Fast DDS reader makes of 'bytes'.
template <typename PubSubType>
typename PubSubType::type Deserialize(const Bytes& bytes) {
  PubSubType type;
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  typename PubSubType::type msg;
  EXPECT_TRUE(type.deserialize(&payload, &msg));
  return msg;
}

template <typename PubSubType>
std::string TypeName() {
  return TypeSupport(new PubSubType()).get_type_name();
}

TEST(Ros2FastDdsCdrTest, TheTypeNamesAreRos2s) {
  EXPECT_EQ(TypeName<sensor_msgs::LaserScan_PubSubType>(), "sensor_msgs::msg::dds_::LaserScan_");
  EXPECT_EQ(TypeName<nav_msgs::Odometry_PubSubType>(), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(TypeName<geometry_msgs::Twist_PubSubType>(), "geometry_msgs::msg::dds_::Twist_");
  EXPECT_EQ(TypeName<geometry_msgs::TwistStamped_PubSubType>(),
            "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_EQ(TypeName<geometry_msgs::PoseStamped_PubSubType>(),
            "geometry_msgs::msg::dds_::PoseStamped_");
}

TEST(Ros2FastDdsCdrTest, ATwistIsSixLittleEndianDoublesAfterTheHeader) {
  geometry_msgs::Twist_ twist;
  twist.linear().x(0.5);
  twist.angular().z(-0.25);
  const Bytes want = cdr_vectors::Twist();
  ASSERT_EQ(want.size(), 52u);
  EXPECT_EQ(Serialize<geometry_msgs::Twist_PubSubType>(twist), want);
  const geometry_msgs::Twist_ back = Deserialize<geometry_msgs::Twist_PubSubType>(want);
  EXPECT_EQ(back, twist);
  EXPECT_EQ(back.linear().x(), 0.5);
  EXPECT_EQ(back.angular().z(), -0.25);
}

TEST(Ros2FastDdsCdrTest, ATwistStampedPadsItsFrameToTheFirstDouble) {
  geometry_msgs::TwistStamped_ twist;
  twist.header().stamp().sec(7);
  twist.header().stamp().nanosec(500);
  twist.header().frame_id("base_link");
  twist.twist().linear().x(0.5);
  twist.twist().angular().z(-0.25);
  const Bytes want = cdr_vectors::TwistStamped();
  ASSERT_EQ(want.size(), 76u);
  EXPECT_EQ(Serialize<geometry_msgs::TwistStamped_PubSubType>(twist), want);
  const geometry_msgs::TwistStamped_ back =
      Deserialize<geometry_msgs::TwistStamped_PubSubType>(want);
  EXPECT_EQ(back.header().frame_id(), "base_link");
  EXPECT_EQ(back.header().stamp().nanosec(), 500u);
  EXPECT_EQ(back.twist().linear().x(), 0.5);
  EXPECT_EQ(back.twist().angular().z(), -0.25);
}

TEST(Ros2FastDdsCdrTest, ALaserScanIsItsHeaderFloatsAndTwoSequences) {
  sensor_msgs::LaserScan_ scan;
  scan.header().stamp().sec(7);
  scan.header().stamp().nanosec(500);
  scan.header().frame_id("laser");
  scan.angle_min(-0.5f);
  scan.angle_max(0.5f);
  scan.angle_increment(0.5f);
  scan.range_min(0.1f);
  scan.range_max(30.0f);
  scan.ranges({1.0f, 2.0f, 3.0f});
  const Bytes want = cdr_vectors::LaserScan();
  ASSERT_EQ(want.size(), 72u);
  EXPECT_EQ(Serialize<sensor_msgs::LaserScan_PubSubType>(scan), want);
  const sensor_msgs::LaserScan_ back = Deserialize<sensor_msgs::LaserScan_PubSubType>(want);
  EXPECT_EQ(back, scan);
  EXPECT_EQ(back.header().stamp().sec(), 7);
  EXPECT_EQ(back.header().frame_id(), "laser");
  EXPECT_EQ(back.angle_min(), -0.5f);
  EXPECT_EQ(back.range_min(), 0.1f);
  EXPECT_EQ(back.range_max(), 30.0f);
  EXPECT_EQ(back.ranges(), (std::vector<float>{1.0f, 2.0f, 3.0f}));
  EXPECT_TRUE(back.intensities().empty());
}

// The doubles align to 8 from the byte after the header (XCDR2 would align them to 4): the
// child frame's end (34) is padded to 40.
TEST(Ros2FastDdsCdrTest, AnOdometryAlignsItsDoublesToEight) {
  nav_msgs::Odometry_ odom;
  odom.header().stamp().sec(7);
  odom.header().stamp().nanosec(500);
  odom.header().frame_id("odom");
  odom.child_frame_id("base_link");
  odom.pose().pose().position().x(1.0);
  odom.pose().pose().orientation().w(1.0);
  odom.twist().twist().linear().x(0.5);
  const Bytes want = cdr_vectors::Odometry();
  ASSERT_EQ(want.size(), 724u);
  const Bytes got = Serialize<nav_msgs::Odometry_PubSubType>(odom);
  EXPECT_EQ(got, want);
  ASSERT_EQ(got.size(), cdr_vectors::kHeaderSize + cdr_vectors::kOdometryEnd);
  // The layout, read back at the offsets: lengths and the first byte of each double.
  auto at = [&got](size_t payload_offset) {
    return got[cdr_vectors::kHeaderSize + payload_offset];
  };
  EXPECT_EQ(at(cdr_vectors::kOdometryChildFrameId), 10u);               // "base_link" + NUL
  EXPECT_EQ(at(cdr_vectors::kOdometryPositionX + 7), 0x3fu);            // 1.0: 00 .. f0 3f
  EXPECT_EQ(at(cdr_vectors::kOdometryOrientation + 3 * 8 + 7), 0x3fu);  // w 1.0
  EXPECT_EQ(at(cdr_vectors::kOdometryTwist + 7), 0x3fu);                // linear.x 0.5: e0 3f
  EXPECT_EQ(at(cdr_vectors::kOdometryTwist + 6), 0xe0u);
  const nav_msgs::Odometry_ back = Deserialize<nav_msgs::Odometry_PubSubType>(want);
  EXPECT_EQ(back, odom);
  EXPECT_EQ(back.child_frame_id(), "base_link");
  EXPECT_EQ(back.pose().pose().position().x(), 1.0);
  EXPECT_EQ(back.pose().pose().orientation().w(), 1.0);
  EXPECT_EQ(back.twist().twist().linear().x(), 0.5);
}

}  // namespace
}  // namespace mirage::robot_bridge::ros2
