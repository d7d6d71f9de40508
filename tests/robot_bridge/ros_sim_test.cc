// mirage-ros-sim as a separate process, driven through a RosRobot on its topics (a real ROS
// master started by ros_robot_test.sh).

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "robot_bridge/ros/ros_robot.h"
#include "tests/robot_bridge/ros_test_support.h"
#include "tests/support/barn_dir.h"
#include "tests/support/child_process.h"
#include "tests/support/temp_dir.h"

namespace mirage::robot_bridge {
namespace {

// mirage-ros-sim as a child process in namespace 'ns' (ROS_NAMESPACE).
class SimProcess : public testing::ChildProcess {
 public:
  void Start(const std::string& ns, const std::vector<std::string>& args,
             const std::string& out_path) {
    std::vector<std::string> argv = {MIRAGE_ROS_SIM_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess::Start(argv, {"ROS_NAMESPACE=" + ns}, out_path);
  }
};

std::string WorldFile(int index) {
  char name[64];
  std::snprintf(name, sizeof(name), "/worlds/world_%03d.txt", index);
  return testing::BarnDir() + name;
}

// The simulator's first scan, odometry and goal through a RosRobot on its topics.
void ExpectSimAtStart(RosRobot* robot, bool goal) {
  ASSERT_TRUE(WaitFor([&] { return robot->LatestScan().has_value(); }, 20.0));
  ASSERT_TRUE(WaitFor([&] { return robot->LatestOdometry().has_value(); }));
  const geometry::LidarSpec ust = geometry::LidarSpec::Ust10lx(30.0);  // the episode's LiDAR
  const ScanReading scan = *robot->LatestScan();
  EXPECT_EQ(scan.scan.layout.beams, ust.beams);
  EXPECT_NEAR(scan.scan.layout.angle_min, ust.angle_min, 1e-6);
  EXPECT_NEAR(scan.scan.layout.AngleMax(), ust.AngleMax(), 1e-6);
  EXPECT_EQ(scan.scan.layout.range_max, 30.0);
  ASSERT_EQ(scan.scan.ranges.size(), 720u);
  int returns = 0;
  for (float r : scan.scan.ranges) returns += std::isfinite(r) ? 1 : 0;
  EXPECT_GT(returns, 100);  // the field ahead and the start box's walls
  const OdometryReading odom = *robot->LatestOdometry();
  EXPECT_NEAR(odom.pose.x, -2.25, 1e-9);  // every BARN world starts here
  EXPECT_NEAR(odom.pose.y, 3.0, 1e-9);
  EXPECT_NEAR(odom.pose.yaw, 1.57, 1e-9);
  EXPECT_EQ(odom.velocity.v, 0.0);
  if (goal) {
    ASSERT_TRUE(WaitFor([&] { return robot->LatestGoal().has_value(); }));
    EXPECT_EQ(robot->LatestGoal()->sequence, 1u);
    EXPECT_NEAR(robot->LatestGoal()->goal.x, -2.25, 1e-9);
    EXPECT_NEAR(robot->LatestGoal()->goal.y, 13.0, 1e-9);
  }
}

// Sends 'cmd' every 50 ms for 'seconds' (or until the simulator exits).
void Drive(RosRobot* robot, SimProcess* sim, robot::Twist cmd, double seconds) {
  const double end = robot->Now() + seconds;
  while (robot->Now() < end && !sim->Poll()) {
    robot->SendCommand(cmd);
    ASSERT_TRUE(robot->WaitUntil(robot->Now() + 0.05).ok());
  }
}

// World 5 has nothing on the line from the start to the goal: full speed ahead reaches it.
TEST(RosSimTest, DrivenThroughRosRobotItReachesTheGoal) {
  testing::ScopedTestDir dir;
  SimProcess sim;
  sim.Start("sim5",
            {"--world", WorldFile(5), "--walls", testing::BarnDir() + "/containment_walls.txt",
             "--publish-goal"},
            dir.path() + "/sim.out");
  absl::StatusOr<std::unique_ptr<RosRobot>> robot = RosRobot::Create(Topics("/sim5"), kNode);
  ASSERT_TRUE(robot.ok()) << robot.status();
  RosRobot* r = robot->get();
  ExpectSimAtStart(r, /*goal=*/true);
  if (HasFatalFailure()) return;
  Drive(r, &sim, {2.0, 0.0}, 20.0);
  ASSERT_TRUE(WaitFor([&] { return sim.Poll().has_value(); }, 2.0)) << sim.Output();
  EXPECT_EQ(*sim.Poll(), 0) << sim.Output();
  EXPECT_NE(sim.Output().find("world 5: reached the goal in"), std::string::npos) << sim.Output();
  // Its last odometry: well up the field, near the goal (tolerance 1 m).
  EXPECT_GT(r->LatestOdometry()->pose.y, 11.5);
  EXPECT_NEAR(r->LatestOdometry()->pose.x, -2.25, 0.05);
}

// World 1 has cylinders on that line. Without commands the base stops on its own (cmd_vel
// timeout); driven straight on, it collides.
TEST(RosSimTest, StopsWithoutCommandsAndReportsACollision) {
  testing::ScopedTestDir dir;
  SimProcess sim;
  sim.Start("sim1",
            {"--world", WorldFile(1), "--walls", testing::BarnDir() + "/containment_walls.txt",
             "--cmd-timeout", "0.3"},
            dir.path() + "/sim.out");
  absl::StatusOr<std::unique_ptr<RosRobot>> robot = RosRobot::Create(Topics("/sim1"), kNode);
  ASSERT_TRUE(robot.ok()) << robot.status();
  RosRobot* r = robot->get();
  ExpectSimAtStart(r, /*goal=*/false);
  if (HasFatalFailure()) return;
  EXPECT_FALSE(r->LatestGoal().has_value());  // not asked to publish one

  Drive(r, &sim, {0.5, 0.0}, 0.6);
  // No more commands: stopped after the 0.3 s timeout and 0.25 s of braking.
  ASSERT_TRUE(WaitFor([&] { return r->LatestOdometry()->velocity.v == 0.0; }, 3.0));
  const double y = r->LatestOdometry()->pose.y;
  EXPECT_GT(y, 3.1);
  ASSERT_TRUE(r->WaitUntil(r->Now() + 0.3).ok());
  EXPECT_EQ(r->LatestOdometry()->pose.y, y);
  EXPECT_FALSE(sim.Poll().has_value());

  Drive(r, &sim, {2.0, 0.0}, 20.0);
  ASSERT_TRUE(WaitFor([&] { return sim.Poll().has_value(); }, 2.0)) << sim.Output();
  EXPECT_EQ(*sim.Poll(), 2) << sim.Output();
  EXPECT_NE(sim.Output().find("world 1: collided in"), std::string::npos) << sim.Output();
}

#ifdef MIRAGE_WITH_PHYSICS
// The same run on the MuJoCo Jackal (--sim physics): the start line names the model, the
// odometry comes from its wheel encoders and gyro (so it moves, ramped by the acceleration
// limit, and stays near the true line), and driving straight on reaches the goal.
TEST(RosSimTest, ThePhysicsRobotIsDrivenThroughRosToo) {
  testing::ScopedTestDir dir;
  SimProcess sim;
  sim.Start("simp5",
            {"--world", WorldFile(5), "--walls", testing::BarnDir() + "/containment_walls.txt",
             "--sim", "physics"},
            dir.path() + "/sim.out");
  absl::StatusOr<std::unique_ptr<RosRobot>> robot = RosRobot::Create(Topics("/simp5"), kNode);
  ASSERT_TRUE(robot.ok()) << robot.status();
  RosRobot* r = robot->get();
  ExpectSimAtStart(r, /*goal=*/false);
  if (HasFatalFailure()) return;
  EXPECT_NE(sim.Output().find("physics (jackal outline) sim"), std::string::npos) << sim.Output();
  Drive(r, &sim, {1.0, 0.0}, 0.3);
  // 0.3 s at 2 m/s^2 at most: no faster than 0.6 m/s (and 5 cm/s of tyre compliance).
  EXPECT_GT(r->LatestOdometry()->velocity.v, 0.1);
  EXPECT_LT(r->LatestOdometry()->velocity.v, 0.65);
  Drive(r, &sim, {1.0, 0.0}, 30.0);
  ASSERT_TRUE(WaitFor([&] { return sim.Poll().has_value(); }, 2.0)) << sim.Output();
  EXPECT_EQ(*sim.Poll(), 0) << sim.Output();
  EXPECT_NE(sim.Output().find("world 5: reached the goal in"), std::string::npos) << sim.Output();
  EXPECT_GT(r->LatestOdometry()->pose.y, 11.5);
  EXPECT_NEAR(r->LatestOdometry()->pose.x, -2.25, 0.1);
}
#endif  // MIRAGE_WITH_PHYSICS

}  // namespace
}  // namespace mirage::robot_bridge
