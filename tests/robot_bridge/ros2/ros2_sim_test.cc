// mirage-ros2-sim as a separate process, driven through a Ros2Robot on its topics (Cyclone DDS
// on both sides, loopback only, a DDS domain per test: 86-89): the latched goal it publishes
// before the robot joins, its scans and odometry, cmd_vel held and timed out, the outcome and
// exit status, SIGTERM.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "robot_bridge/ros2/ros2_robot.h"
#include "tests/support/barn_dir.h"
#include "tests/support/child_process.h"
#include "tests/support/temp_dir.h"

namespace mirage::robot_bridge {
namespace {

constexpr char kLoopback[] =
    "file://" MIRAGE_SOURCE_DIR "/tests/robot_bridge/ros2/cyclonedds_loopback.xml";

bool WaitFor(const std::function<bool()>& done, double seconds = 10.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

std::vector<std::string> SimArgs(int world, std::vector<std::string> extra) {
  char name[64];
  std::snprintf(name, sizeof(name), "/worlds/world_%03d.txt", world);
  std::vector<std::string> argv = {MIRAGE_ROS2_SIM_BINARY, "--world", testing::BarnDir() + name,
                                   "--walls", testing::BarnDir() + "/containment_walls.txt"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// The simulator in 'domain' and a Ros2Robot (options 'o') on its topics.
struct Rig {
  Rig(int world, int domain, const std::vector<std::string>& flags, Ros2RobotOptions o = {}) {
    setenv("CYCLONEDDS_URI", kLoopback, 1);
    sim.Start(
        SimArgs(world, flags),
        {std::string("CYCLONEDDS_URI=") + kLoopback, "ROS_DOMAIN_ID=" + std::to_string(domain)},
        dir.path() + "/sim.out");
    o.domain_id = domain;
    absl::StatusOr<std::unique_ptr<Ros2Robot>> r = Ros2Robot::Create(o);
    EXPECT_TRUE(r.ok()) << r.status();
    if (r.ok()) robot = *std::move(r);
  }
  // Sends 'cmd' every 50 ms for 'seconds' (or until the simulator exits).
  void Drive(robot::Twist cmd, double seconds) {
    const double end = robot->Now() + seconds;
    while (robot->Now() < end && !sim.Poll()) {
      robot->SendCommand(cmd);
      ASSERT_TRUE(robot->WaitUntil(robot->Now() + 0.05).ok());
    }
  }
  testing::ScopedTestDir dir;
  testing::ChildProcess sim;
  std::unique_ptr<Ros2Robot> robot;
};

void ExpectAtStart(Ros2Robot* robot) {
  ASSERT_TRUE(WaitFor([&] { return robot->LatestScan().has_value(); }, 20.0));
  ASSERT_TRUE(WaitFor([&] { return robot->LatestOdometry().has_value(); }));
  const geometry::LidarSpec ust = geometry::LidarSpec::Ust10lx(30.0);  // the episode's LiDAR
  const ScanReading scan = *robot->LatestScan();
  EXPECT_EQ(scan.scan.layout.beams, ust.beams);
  EXPECT_NEAR(scan.scan.layout.angle_min, ust.angle_min, 1e-6);
  EXPECT_NEAR(scan.scan.layout.AngleMax(), ust.AngleMax(), 1e-6);
  int returns = 0;
  for (float r : scan.scan.ranges) returns += std::isfinite(r) ? 1 : 0;
  EXPECT_GT(returns, 100);  // the field ahead and the start box's walls
  const OdometryReading odom = *robot->LatestOdometry();
  EXPECT_NEAR(odom.pose.x, -2.25, 1e-9);  // every BARN world starts here
  EXPECT_NEAR(odom.pose.y, 3.0, 1e-9);
  EXPECT_NEAR(odom.pose.yaw, 1.57, 1e-9);
}

// World 5 has nothing on the line from the start to the goal: full speed ahead reaches it. The
// goal was published latched before the robot joined; the topics are in a namespace.
TEST(Ros2SimTest, DrivenThroughRos2RobotItReachesTheLatchedGoal) {
  Ros2RobotOptions o;
  o.ns = "/sim5";
  Rig rig(5, 86, {"--publish-goal", "--namespace", "/sim5"}, o);
  ASSERT_NE(rig.robot, nullptr);
  ExpectAtStart(rig.robot.get());
  if (HasFatalFailure()) return;
  ASSERT_TRUE(WaitFor([&] { return rig.robot->LatestGoal().has_value(); }));
  EXPECT_NEAR(rig.robot->LatestGoal()->goal.y, 13.0, 1e-9);
  rig.Drive({2.0, 0.0}, 20.0);
  ASSERT_TRUE(WaitFor([&] { return rig.sim.Poll().has_value(); }, 2.0)) << rig.sim.Output();
  EXPECT_EQ(*rig.sim.Poll(), 0) << rig.sim.Output();
  EXPECT_NE(rig.sim.Output().find("world 5: reached the goal in"), std::string::npos)
      << rig.sim.Output();
  EXPECT_GT(rig.robot->LatestOdometry()->pose.y, 11.5);
  EXPECT_EQ(rig.robot->stats().dropped_scans + rig.robot->stats().dropped_odometry, 0);
}

// World 1 has cylinders on that line. Without commands the base stops on its own (cmd_vel
// timeout); driven straight on, it collides. Stamped commands, reliable scans.
TEST(Ros2SimTest, StopsWithoutCommandsAndReportsACollision) {
  Ros2RobotOptions o;
  o.cmd_vel_stamped = true;
  Rig rig(1, 87, {"--cmd-timeout", "0.3", "--cmd-vel-stamped", "--reliable-scan"}, o);
  ASSERT_NE(rig.robot, nullptr);
  ExpectAtStart(rig.robot.get());
  if (HasFatalFailure()) return;
  EXPECT_FALSE(rig.robot->LatestGoal().has_value());  // not asked to publish one
  rig.Drive({0.5, 0.0}, 0.6);
  ASSERT_TRUE(WaitFor([&] { return rig.robot->LatestOdometry()->velocity.v == 0.0; }, 3.0));
  const double y = rig.robot->LatestOdometry()->pose.y;
  EXPECT_GT(y, 3.1);
  ASSERT_TRUE(rig.robot->WaitUntil(rig.robot->Now() + 0.3).ok());
  EXPECT_EQ(rig.robot->LatestOdometry()->pose.y, y);
  EXPECT_FALSE(rig.sim.Poll().has_value());
  rig.Drive({2.0, 0.0}, 20.0);
  ASSERT_TRUE(WaitFor([&] { return rig.sim.Poll().has_value(); }, 2.0)) << rig.sim.Output();
  EXPECT_EQ(*rig.sim.Poll(), 2) << rig.sim.Output();
  EXPECT_NE(rig.sim.Output().find("world 1: collided in"), std::string::npos) << rig.sim.Output();
}

// A command of the wrong type (Twist to a simulator that takes TwistStamped) does not match:
// the base never moves. SIGTERM then ends the run early with status 4.
TEST(Ros2SimTest, AnotherCmdVelTypeDoesNotMatchAndSigtermStopsIt) {
  Rig rig(1, 88, {"--cmd-vel-stamped"});
  ASSERT_NE(rig.robot, nullptr);
  ExpectAtStart(rig.robot.get());
  if (HasFatalFailure()) return;
  rig.Drive({1.0, 0.0}, 1.0);
  EXPECT_NEAR(rig.robot->LatestOdometry()->pose.y, 3.0, 1e-9);
  rig.sim.Signal(SIGTERM);
  ASSERT_TRUE(WaitFor([&] { return rig.sim.Poll().has_value(); }, 5.0)) << rig.sim.Output();
  EXPECT_EQ(*rig.sim.Poll(), 4) << rig.sim.Output();
  EXPECT_NE(rig.sim.Output().find("stopped before the end"), std::string::npos) << rig.sim.Output();
}

// A domain out of range is refused with status 1 and a message.
TEST(Ros2SimTest, ABadDomainIsRefused) {
  testing::ScopedTestDir dir;
  testing::ChildProcess sim;
  sim.Start(SimArgs(1, {}), {std::string("CYCLONEDDS_URI=") + kLoopback, "ROS_DOMAIN_ID=999"},
            dir.path() + "/sim.out");
  ASSERT_TRUE(WaitFor([&] { return sim.Poll().has_value(); }, 5.0));
  EXPECT_EQ(*sim.Poll(), 1);
  EXPECT_NE(sim.Output().find("ROS_DOMAIN_ID"), std::string::npos) << sim.Output();
}

}  // namespace
}  // namespace mirage::robot_bridge
