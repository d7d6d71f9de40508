#ifndef MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_CDR_VECTORS_H_
#define MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_CDR_VECTORS_H_

// ROS 2 messages in the CDR encoding written out by hand (docs/design/ros2_backend.md section 3),
// the bytes both DDS implementations must put on the wire: Cyclone DDS's (ros2_cdr_test.cc, the
// bridge's side) and Fast DDS's (ros2_peer/ros2_fastdds_cdr_test.cc, the test peer's side).
// XCDR1 (PLAIN_CDR), little endian, after the 4-byte encapsulation header 00 01 00 00; each
// primitive aligned to its size from the byte after the header (doubles to 8), strings a uint32
// length with the NUL counted then the bytes and the NUL, sequences a uint32 count then the
// elements, arrays (covariance[36]) no prefix, padding zero. Each function names the message it
// encodes; the tests build that message and compare.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace mirage::robot_bridge::ros2::cdr_vectors {

using Bytes = std::vector<uint8_t>;

inline void Append(Bytes* b, std::initializer_list<uint8_t> bytes) { b->insert(b->end(), bytes); }
inline void AppendZeros(Bytes* b, size_t n) { b->insert(b->end(), n, uint8_t{0}); }

// Byte offsets in the payload, i.e. counted from the byte after the encapsulation header (the
// CDR alignment origin): add kHeaderSize for an index into the serialized bytes.
constexpr size_t kHeaderSize = 4;
constexpr size_t kOdometryChildFrameId = 20;  // the child_frame_id's length
constexpr size_t kOdometryPositionX = 40;     // after "base_link\0" ends at 34, padded to 8
constexpr size_t kOdometryOrientation = 64;   // x, y, z, w: 64-95
constexpr size_t kOdometryPoseCovariance = 96;
constexpr size_t kOdometryTwist = 384;  // linear x, y, z, angular x, y, z: 384-431
constexpr size_t kOdometryTwistCovariance = 432;
constexpr size_t kOdometryEnd = 720;

// geometry_msgs/Twist{linear.x 0.5, angular.z -0.25}: 52 bytes.
inline Bytes Twist() {
  Bytes b = {0x00, 0x01, 0x00, 0x00};                                // CDR_LE, no options
  Append(&b, {0, 0, 0, 0, 0, 0, 0xe0, 0x3f});                        // linear.x 0.5
  for (int i = 0; i < 4; ++i) Append(&b, {0, 0, 0, 0, 0, 0, 0, 0});  // linear.y, z, angular.x, y
  Append(&b, {0, 0, 0, 0, 0, 0, 0xd0, 0xbf});                        // angular.z -0.25
  return b;
}

// geometry_msgs/TwistStamped{stamp 7 s + 500 ns, frame "base_link", linear.x 0.5,
// angular.z -0.25}: 76 bytes.
inline Bytes TwistStamped() {
  Bytes b = {0x00, 0x01, 0x00, 0x00};                    // CDR_LE, no options
  Append(&b, {0x07, 0, 0, 0, 0xf4, 0x01, 0, 0});         // stamp 7 s, 500 ns
  Append(&b, {0x0a, 0, 0, 0});                           // frame_id: 10 bytes with the NUL
  Append(&b, {'b', 'a', 's', 'e', '_', 'l', 'i', 'n'});  // "base_lin"
  Append(&b, {'k', 0, 0, 0});                            // "k\0", ends at 22, pad to 24 (doubles)
  Append(&b, {0, 0, 0, 0, 0, 0, 0xe0, 0x3f});            // twist.linear.x 0.5
  for (int i = 0; i < 4; ++i) Append(&b, {0, 0, 0, 0, 0, 0, 0, 0});  // linear.y, z, angular.x, y
  Append(&b, {0, 0, 0, 0, 0, 0, 0xd0, 0xbf});                        // angular.z -0.25
  return b;
}

// sensor_msgs/LaserScan{stamp 7 s + 500 ns, frame "laser", angle_min -0.5, angle_max 0.5,
// angle_increment 0.5, time_increment 0, scan_time 0, range_min 0.1f, range_max 30,
// ranges [1, 2, 3], no intensities}: 72 bytes.
inline Bytes LaserScan() {
  Bytes b = {0x00, 0x01, 0x00, 0x00};                               // CDR_LE, no options
  Append(&b, {0x07, 0, 0, 0, 0xf4, 0x01, 0, 0});                    // stamp 7 s, 500 ns
  Append(&b, {0x06, 0, 0, 0, 'l', 'a', 's', 'e', 'r', 0, 0, 0});    // "laser\0", pad to 4
  Append(&b, {0, 0, 0, 0xbf, 0, 0, 0, 0x3f, 0, 0, 0, 0x3f});        // -0.5, 0.5, 0.5
  Append(&b, {0, 0, 0, 0, 0, 0, 0, 0});                             // time_inc, scan_time
  Append(&b, {0xcd, 0xcc, 0xcc, 0x3d, 0, 0, 0xf0, 0x41});           // 0.1f, 30
  Append(&b, {0x03, 0, 0, 0});                                      // ranges: 3 of them
  Append(&b, {0, 0, 0x80, 0x3f, 0, 0, 0, 0x40, 0, 0, 0x40, 0x40});  // 1, 2, 3
  Append(&b, {0, 0, 0, 0});                                         // intensities: none
  return b;
}

// nav_msgs/Odometry{stamp 7 s + 500 ns, frame "odom", child "base_link", position.x 1,
// orientation w 1, twist linear.x 0.5, zero covariances}: 724 bytes, at the offsets above.
inline Bytes Odometry() {
  Bytes b = {0x00, 0x01, 0x00, 0x00};                            // CDR_LE, no options
  Append(&b, {0x07, 0, 0, 0, 0xf4, 0x01, 0, 0});                 // stamp 7 s, 500 ns
  Append(&b, {0x05, 0, 0, 0, 'o', 'd', 'o', 'm', 0, 0, 0, 0});   // "odom\0", pad to 20
  Append(&b, {0x0a, 0, 0, 0});                                   // child_frame_id: 10 bytes
  Append(&b, {'b', 'a', 's', 'e', '_', 'l', 'i', 'n', 'k', 0});  // "base_link\0", ends at 34
  AppendZeros(&b, 6);                                            // pad to 40 (doubles: 8)
  Append(&b, {0, 0, 0, 0, 0, 0, 0xf0, 0x3f});                    // position.x 1 (at 40)
  AppendZeros(&b, 2 * 8);                                        // position.y, z
  AppendZeros(&b, 3 * 8);                                        // orientation.x, y, z (at 64)
  Append(&b, {0, 0, 0, 0, 0, 0, 0xf0, 0x3f});                    // orientation.w 1
  AppendZeros(&b, 36 * 8);                                       // pose covariance (96-383)
  Append(&b, {0, 0, 0, 0, 0, 0, 0xe0, 0x3f});                    // twist linear.x 0.5 (at 384)
  AppendZeros(&b, 5 * 8);                                        // linear.y, z, angular.x, y, z
  AppendZeros(&b, 36 * 8);                                       // twist covariance (432-719)
  return b;
}

}  // namespace mirage::robot_bridge::ros2::cdr_vectors

#endif  // MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_CDR_VECTORS_H_
