// The ROS 2 backend's own cost (robot_bridge/ros2): a LaserScan message to the core's Scan (720
// beams, the UST-10LX; 1081, a UTM-30LX-sized scan), a scan from a DDS writer to the bridge's
// LatestScan (write, serialize, Cyclone's delivery, the receive thread's wake-up and the
// conversion), and a cmd_vel's write. The arrival is timed between two participants in this
// process, on loopback only (tests/robot_bridge/ros2/cyclonedds_loopback.xml), domain 99: a
// floor for a robot's scan on the same host, without the second process's scheduling.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "core/geometry/lidar_spec.h"
#include "robot_bridge/ros2/dds_participant.h"
#include "robot_bridge/ros2/ros2_convert.h"
#include "robot_bridge/ros2/ros2_robot.h"
#include "ros2_msgs.h"

namespace mirage::robot_bridge {
namespace {

constexpr uint32_t kDomain = 99;

geometry::LidarSpec Layout(int beams) {
  geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  if (beams != spec.beams) {  // the same 270 degrees, finer
    spec.angle_increment = spec.angle_increment * (spec.beams - 1) / (beams - 1);
    spec.beams = beams;
  }
  return spec;
}

void BM_Ros2ScanFromMessage(benchmark::State& state) {
  const geometry::LidarSpec spec = Layout(static_cast<int>(state.range(0)));
  std::vector<float> ranges(static_cast<size_t>(spec.beams), 3.0f);
  sensor_msgs_msg_dds__LaserScan_ msg{};
  ros2::ScanToMessage(spec, ranges, &msg);
  planning::Scan scan;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ros2::ScanFromMessage(msg, {}, &scan));
  }
}
BENCHMARK(BM_Ros2ScanFromMessage)->Arg(720)->Arg(1081);

// A robot's participant and the bridge's Ros2Robot, matched.
struct Rig {
  Rig() {
    setenv("CYCLONEDDS_URI",
           "file://" MIRAGE_SOURCE_DIR "/tests/robot_bridge/ros2/cyclonedds_loopback.xml", 1);
    Ros2RobotOptions o;
    o.domain_id = kDomain;
    robot = *Ros2Robot::Create(o);
    peer.emplace(*ros2::DdsParticipant::Create(kDomain));
    scan_writer = *peer->Writer(*peer->Topic(&sensor_msgs_msg_dds__LaserScan__desc, "rt/scan"),
                                ros2::EndpointQos::SensorData(5));
    cmd_reader = *peer->Reader(*peer->Topic(&geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel"),
                               ros2::EndpointQos::Reliable(10));
    while (ros2::MatchedCount(scan_writer, true) == 0 ||
           ros2::MatchedCount(cmd_reader, false) == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::unique_ptr<Ros2Robot> robot;
  std::optional<ros2::DdsParticipant> peer;
  dds_entity_t scan_writer = 0, cmd_reader = 0;
};

void BM_Ros2ScanArrival(benchmark::State& state) {
  Rig rig;
  const geometry::LidarSpec spec = Layout(static_cast<int>(state.range(0)));
  std::vector<float> ranges(static_cast<size_t>(spec.beams), 3.0f);
  sensor_msgs_msg_dds__LaserScan_ msg{};
  msg.header.frame_id = const_cast<char*>("laser");
  ros2::ScanToMessage(spec, ranges, &msg);
  for (auto _ : state) {
    const int64_t before = rig.robot->stats().scans;
    dds_write(rig.scan_writer, &msg);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    while (rig.robot->stats().scans == before) {  // best effort: a lost one is written again
      if (std::chrono::steady_clock::now() > give_up) {
        state.counters["lost"] += 1;
        break;
      }
    }
  }
}
BENCHMARK(BM_Ros2ScanArrival)->Arg(720)->Arg(1081)->UseRealTime();

void BM_Ros2SendCommand(benchmark::State& state) {
  Rig rig;
  for (auto _ : state) {
    rig.robot->SendCommand({0.5, 0.1});
  }
}
BENCHMARK(BM_Ros2SendCommand)->UseRealTime();

}  // namespace
}  // namespace mirage::robot_bridge

BENCHMARK_MAIN();
