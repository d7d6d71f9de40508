// The ROS 2 messages as Cyclone DDS serializes them, against a CDR encoding written out by hand:
// XCDR1 (PLAIN_CDR), little endian, after the 4-byte encapsulation header 00 01 00 00; each
// primitive aligned to its size from the byte after the header (doubles to 8), strings a
// uint32 length with the NUL counted, sequences a uint32 count. These are the bytes a ROS 2
// node on either RMW (rmw_cyclonedds, rmw_fastrtps) puts on the wire for the same message
// (docs/design/ros2_backend.md), and the DDS type names are ROS 2's. The hand-written bytes are
// cdr_vectors.h's, which ros2_peer/ros2_fastdds_cdr_test.cc checks Fast DDS against too.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "ros2_msgs.h"
#include "tests/robot_bridge/ros2/cdr_vectors.h"

namespace mirage::robot_bridge::ros2 {
namespace {

using cdr_vectors::Bytes;

// One participant in 'domain' with a writer and a reader of 'desc' on 'topic' (loopback only):
// one 'sample' as the reader receives it, in the serialized form the writer put it in.
class Loop {
 public:
  Loop(uint32_t domain, const dds_topic_descriptor_t* desc, const char* topic) {
    setenv("CYCLONEDDS_URI",
           "file://" MIRAGE_SOURCE_DIR "/tests/robot_bridge/ros2/cyclonedds_loopback.xml", 1);
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    EXPECT_GT(participant_, 0) << dds_strretcode(participant_);
    topic_ = dds_create_topic(participant_, desc, topic, nullptr, nullptr);
    EXPECT_GT(topic_, 0) << dds_strretcode(topic_);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos, 1, &xcdr1);
    reader_ = dds_create_reader(participant_, topic_, qos, nullptr);
    writer_ = dds_create_writer(participant_, topic_, qos, nullptr);
    dds_delete_qos(qos);
    EXPECT_GT(reader_, 0) << dds_strretcode(reader_);
    EXPECT_GT(writer_, 0) << dds_strretcode(writer_);
  }
  ~Loop() { dds_delete(participant_); }

  Bytes Roundtrip(const void* sample) {
    EXPECT_EQ(dds_write(writer_, sample), DDS_RETCODE_OK);
    for (int i = 0; i < 200; ++i) {
      struct ddsi_serdata* sd = nullptr;
      dds_sample_info_t si;
      if (dds_takecdr(reader_, &sd, 1, &si, DDS_ANY_STATE) == 1) {
        Bytes out(ddsi_serdata_size(sd));
        ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
        ddsi_serdata_unref(sd);
        return out;
      }
      dds_sleepfor(DDS_MSECS(10));
    }
    ADD_FAILURE() << "nothing arrived in 2 s";
    return {};
  }
  std::string TypeName() const {
    char name[256] = "";
    dds_get_type_name(topic_, name, sizeof(name));
    return name;
  }

 private:
  dds_entity_t participant_ = 0, topic_ = 0, reader_ = 0, writer_ = 0;
};

TEST(Ros2CdrTest, ATwistIsSixLittleEndianDoublesAfterTheHeader) {
  Loop loop(61, &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel");
  EXPECT_EQ(loop.TypeName(), "geometry_msgs::msg::dds_::Twist_");
  geometry_msgs_msg_dds__Twist_ twist{};
  twist.linear.x = 0.5;
  twist.angular.z = -0.25;
  const Bytes want = cdr_vectors::Twist();
  ASSERT_EQ(want.size(), 52u);
  EXPECT_EQ(loop.Roundtrip(&twist), want);
}

TEST(Ros2CdrTest, ATwistStampedPadsItsFrameToTheFirstDouble) {
  // Domain 61 too, on a topic of its own, so it can't cross the Twist test run beside it.
  Loop loop(61, &geometry_msgs_msg_dds__TwistStamped__desc, "rt/cmd_vel_stamped");
  EXPECT_EQ(loop.TypeName(), "geometry_msgs::msg::dds_::TwistStamped_");
  char frame[] = "base_link";
  geometry_msgs_msg_dds__TwistStamped_ twist{};
  twist.header.stamp.sec = 7;
  twist.header.stamp.nanosec = 500;
  twist.header.frame_id = frame;
  twist.twist.linear.x = 0.5;
  twist.twist.angular.z = -0.25;
  const Bytes want = cdr_vectors::TwistStamped();
  ASSERT_EQ(want.size(), 76u);
  EXPECT_EQ(loop.Roundtrip(&twist), want);
}

TEST(Ros2CdrTest, ALaserScanIsItsHeaderFloatsAndTwoSequences) {
  Loop loop(62, &sensor_msgs_msg_dds__LaserScan__desc, "rt/scan");
  EXPECT_EQ(loop.TypeName(), "sensor_msgs::msg::dds_::LaserScan_");
  float ranges[3] = {1.0f, 2.0f, 3.0f};
  char frame[] = "laser";
  sensor_msgs_msg_dds__LaserScan_ scan{};
  scan.header.stamp.sec = 7;
  scan.header.stamp.nanosec = 500;
  scan.header.frame_id = frame;
  scan.angle_min = -0.5f;
  scan.angle_max = 0.5f;
  scan.angle_increment = 0.5f;
  scan.range_min = 0.1f;
  scan.range_max = 30.0f;
  scan.ranges._length = scan.ranges._maximum = 3;
  scan.ranges._buffer = ranges;
  scan.ranges._release = false;
  const Bytes want = cdr_vectors::LaserScan();
  ASSERT_EQ(want.size(), 72u);
  EXPECT_EQ(loop.Roundtrip(&scan), want);
}

// The doubles align to 8 from the byte after the header (XCDR2 would align them to 4): the
// child frame's end (34) is padded to 40.
TEST(Ros2CdrTest, AnOdometryAlignsItsDoublesToEight) {
  Loop loop(60, &nav_msgs_msg_dds__Odometry__desc, "rt/odom");
  EXPECT_EQ(loop.TypeName(), "nav_msgs::msg::dds_::Odometry_");
  char frame[] = "odom";
  char child[] = "base_link";
  nav_msgs_msg_dds__Odometry_ odom{};
  odom.header.stamp.sec = 7;
  odom.header.stamp.nanosec = 500;
  odom.header.frame_id = frame;
  odom.child_frame_id = child;
  odom.pose.pose.position.x = 1.0;
  odom.pose.pose.orientation.w = 1.0;
  odom.twist.twist.linear.x = 0.5;
  const Bytes want = cdr_vectors::Odometry();
  ASSERT_EQ(want.size(), 724u);
  ASSERT_EQ(want.size(), cdr_vectors::kHeaderSize + cdr_vectors::kOdometryEnd);
  EXPECT_EQ(want[cdr_vectors::kHeaderSize + cdr_vectors::kOdometryChildFrameId], 10u);
  EXPECT_EQ(want[cdr_vectors::kHeaderSize + cdr_vectors::kOdometryPositionX + 7], 0x3fu);
  EXPECT_EQ(loop.Roundtrip(&odom), want);
}

}  // namespace
}  // namespace mirage::robot_bridge::ros2
