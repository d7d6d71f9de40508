// The ROS 2 messages as Cyclone DDS serializes them, against a CDR encoding written out by hand:
// XCDR1 (PLAIN_CDR), little endian, after the 4-byte encapsulation header 00 01 00 00; each
// primitive aligned to its size from the byte after the header (doubles to 8), strings a
// uint32 length with the NUL counted, sequences a uint32 count. These are the bytes a ROS 2
// node on either RMW (rmw_cyclonedds, rmw_fastrtps) puts on the wire for the same message
// (docs/design/ros2_backend.md), and the DDS type names are ROS 2's.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "ros2_msgs.h"

namespace mirage::robot_bridge::ros2 {
namespace {

using Bytes = std::vector<uint8_t>;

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

void Append(Bytes* b, std::initializer_list<uint8_t> bytes) { b->insert(b->end(), bytes); }

TEST(Ros2CdrTest, ATwistIsSixLittleEndianDoublesAfterTheHeader) {
  Loop loop(61, &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel");
  EXPECT_EQ(loop.TypeName(), "geometry_msgs::msg::dds_::Twist_");
  geometry_msgs_msg_dds__Twist_ twist{};
  twist.linear.x = 0.5;
  twist.angular.z = -0.25;
  Bytes want = {0x00, 0x01, 0x00, 0x00};                                // CDR_LE, no options
  Append(&want, {0, 0, 0, 0, 0, 0, 0xe0, 0x3f});                        // linear.x 0.5
  for (int i = 0; i < 4; ++i) Append(&want, {0, 0, 0, 0, 0, 0, 0, 0});  // linear.y, z, angular.x, y
  Append(&want, {0, 0, 0, 0, 0, 0, 0xd0, 0xbf});                        // angular.z -0.25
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
  Bytes want = {0x00, 0x01, 0x00, 0x00};
  Append(&want, {0x07, 0, 0, 0, 0xf4, 0x01, 0, 0});                  // stamp 7 s, 500 ns
  Append(&want, {0x06, 0, 0, 0, 'l', 'a', 's', 'e', 'r', 0, 0, 0});  // "laser\0", pad to 4
  Append(&want, {0, 0, 0, 0xbf, 0, 0, 0, 0x3f, 0, 0, 0, 0x3f});      // -0.5, 0.5, 0.5
  Append(&want, {0, 0, 0, 0, 0, 0, 0, 0});                           // time_inc, scan_time
  Append(&want, {0xcd, 0xcc, 0xcc, 0x3d, 0, 0, 0xf0, 0x41});         // 0.1f, 30
  Append(&want, {0x03, 0, 0, 0, 0, 0, 0x80, 0x3f, 0, 0, 0, 0x40, 0, 0, 0x40, 0x40});  // 1, 2, 3
  Append(&want, {0, 0, 0, 0});  // no intensities
  ASSERT_EQ(want.size(), 72u);
  EXPECT_EQ(loop.Roundtrip(&scan), want);
}

}  // namespace
}  // namespace mirage::robot_bridge::ros2
