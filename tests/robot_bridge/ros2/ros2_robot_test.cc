// Ros2Robot against peers on DDS in the same process (Cyclone; the Fast DDS peer is
// ros2_bridge_test's): readings with their frames checked and stamped on arrival, scans from
// best-effort and reliable publishers, goals from a volatile writer (RViz2) and a latched one
// published before the bridge came up (counted once), cmd_vel as Twist and TwistStamped, the
// latched goal_reached reaching a reader that joins later, namespaces, domains kept apart, the
// options refused. Loopback only; each test in a domain of its own (63-69, 80-85, 89).
#include "robot_bridge/ros2/ros2_robot.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/geometry/lidar_spec.h"
#include "robot_bridge/ros2/dds_participant.h"
#include "robot_bridge/ros2/ros2_convert.h"
#include "ros2_msgs.h"

namespace mirage::robot_bridge {
namespace {

using ros2::DdsParticipant;
using ros2::EndpointQos;

void UseLoopback() {
  setenv("CYCLONEDDS_URI",
         "file://" MIRAGE_SOURCE_DIR "/tests/robot_bridge/ros2/cyclonedds_loopback.xml", 1);
  unsetenv("ROS_DOMAIN_ID");
}

bool WaitFor(const std::function<bool()>& done, double seconds = 5.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// The robot's side: a participant with writers and readers of its own.
class Peer {
 public:
  explicit Peer(uint32_t domain) : p_(*DdsParticipant::Create(domain)) {}

  dds_entity_t Writer(const dds_topic_descriptor_t* desc, const std::string& topic,
                      const EndpointQos& qos) {
    return *p_.Writer(*p_.Topic(desc, topic), qos);
  }
  dds_entity_t Reader(const dds_topic_descriptor_t* desc, const std::string& topic,
                      const EndpointQos& qos) {
    return *p_.Reader(*p_.Topic(desc, topic), qos);
  }

 private:
  DdsParticipant p_;
};

// Takes one sample of type Msg from 'reader' within 'seconds' into *out (copied by 'copy').
template <typename Msg, typename Out>
bool TakeOne(dds_entity_t reader, Out* out, const std::function<Out(const Msg&)>& copy,
             double seconds = 5.0) {
  return WaitFor(
      [&] {
        void* samples[1] = {nullptr};
        dds_sample_info_t info[1];
        const dds_return_t n = dds_take(reader, samples, info, 1, 1);
        if (n <= 0) return false;
        const bool valid = info[0].valid_data;
        if (valid) *out = copy(*static_cast<const Msg*>(samples[0]));
        dds_return_loan(reader, samples, n);
        return valid;
      },
      seconds);
}

std::unique_ptr<Ros2Robot> MakeRobot(uint32_t domain, Ros2RobotOptions o = {}) {
  o.domain_id = static_cast<int>(domain);
  absl::StatusOr<std::unique_ptr<Ros2Robot>> robot = Ros2Robot::Create(o);
  EXPECT_TRUE(robot.ok()) << robot.status();
  return robot.ok() ? *std::move(robot) : nullptr;
}

sensor_msgs_msg_dds__LaserScan_ ScanMessage(const geometry::LidarSpec& spec,
                                            const std::vector<float>& ranges) {
  static char frame[] = "laser";
  sensor_msgs_msg_dds__LaserScan_ msg{};
  msg.header.frame_id = frame;
  ros2::ScanToMessage(spec, ranges, &msg);
  return msg;
}

nav_msgs_msg_dds__Odometry_ OdomMessage(const char* frame, double x, double y, double yaw) {
  nav_msgs_msg_dds__Odometry_ msg{};
  msg.header.frame_id = const_cast<char*>(frame);
  msg.child_frame_id = const_cast<char*>("base_link");
  msg.pose.pose.position.x = x;
  msg.pose.pose.position.y = y;
  msg.pose.pose.orientation = ros2::QuaternionFromYaw(yaw);
  msg.twist.twist.linear.x = 0.4;
  msg.twist.twist.angular.z = -0.1;
  return msg;
}

geometry_msgs_msg_dds__PoseStamped_ GoalMessage(const char* frame, double x, double y, int sec) {
  geometry_msgs_msg_dds__PoseStamped_ msg{};
  msg.header.frame_id = const_cast<char*>(frame);
  msg.header.stamp.sec = sec;
  msg.pose.position.x = x;
  msg.pose.position.y = y;
  msg.pose.orientation.w = 1.0;
  return msg;
}

class Ros2RobotTest : public ::testing::Test {
 protected:
  void SetUp() override { UseLoopback(); }
};

TEST_F(Ros2RobotTest, ScansFromBestEffortAndReliablePublishersArriveStampedOnArrival) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(63);
  ASSERT_NE(robot, nullptr);
  EXPECT_EQ(robot->topics().scan, "rt/scan");
  Peer peer(63);
  const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  for (const EndpointQos& qos : {EndpointQos::SensorData(5), EndpointQos::Reliable(10)}) {
    const dds_entity_t w = peer.Writer(&sensor_msgs_msg_dds__LaserScan__desc, "rt/scan", qos);
    ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(w, true) > 0; }));
    const int64_t before = robot->stats().scans;
    std::vector<float> ranges(720, qos.reliable ? 2.0f : 1.0f);
    const sensor_msgs_msg_dds__LaserScan_ msg = ScanMessage(spec, ranges);
    // Best effort may drop a sample: write until one arrives.
    ASSERT_TRUE(WaitFor([&] {
      dds_write(w, &msg);
      return robot->stats().scans > before;
    }));
    const double now = robot->Now();
    std::optional<ScanReading> scan = robot->LatestScan();
    ASSERT_TRUE(scan.has_value());
    EXPECT_NEAR(scan->stamp, now, 0.1);
    EXPECT_EQ(scan->scan.layout.beams, 720);
    EXPECT_EQ(scan->scan.layout.angle_min, static_cast<double>(static_cast<float>(spec.angle_min)));
    EXPECT_EQ(scan->scan.ranges.front(), ranges.front());
    dds_delete(w);
  }
  EXPECT_EQ(robot->stats().dropped_scans, 0);
}

// Bad messages are dropped and counted, and leave the last good reading as it was.
TEST_F(Ros2RobotTest, MalformedScansAndOdometryAreDroppedAndChangeNothing) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(89);
  ASSERT_NE(robot, nullptr);
  Peer peer(89);
  const dds_entity_t scans =
      peer.Writer(&sensor_msgs_msg_dds__LaserScan__desc, "rt/scan", EndpointQos::Reliable(10));
  const dds_entity_t odom =
      peer.Writer(&nav_msgs_msg_dds__Odometry__desc, "rt/odom", EndpointQos::Reliable(10));
  ASSERT_TRUE(WaitFor(
      [&] { return ros2::MatchedCount(scans, true) > 0 && ros2::MatchedCount(odom, true) > 0; }));
  const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  std::vector<float> good(720, 1.5f);
  const sensor_msgs_msg_dds__LaserScan_ ok = ScanMessage(spec, good);
  dds_write(scans, &ok);
  ASSERT_TRUE(WaitFor([&] { return robot->stats().scans == 1; }));
  const nav_msgs_msg_dds__Odometry_ ok_odom = OdomMessage("odom", 1.0, 2.0, 0.3);
  dds_write(odom, &ok_odom);
  ASSERT_TRUE(WaitFor([&] { return robot->stats().odometry == 1; }));
  const double scan_stamp = robot->LatestScan()->stamp;

  std::vector<float> bad(720, 1.5f);
  sensor_msgs_msg_dds__LaserScan_ zero_step = ScanMessage(spec, bad);
  zero_step.angle_increment = 0.0f;  // 720 beams in one direction
  sensor_msgs_msg_dds__LaserScan_ nan_angle = ScanMessage(spec, bad);
  nan_angle.angle_min = std::nanf("");
  std::vector<float> none;
  sensor_msgs_msg_dds__LaserScan_ empty = ScanMessage(spec, none);
  // One at a time: the sensor readers keep only the newest sample (depth 1).
  int64_t dropped = 0;
  for (const auto* m : {&zero_step, &nan_angle, &empty}) {
    dds_write(scans, m);
    ASSERT_TRUE(WaitFor([&] { return robot->stats().dropped_scans == dropped + 1; }));
    ++dropped;
  }
  nav_msgs_msg_dds__Odometry_ nan_odom = OdomMessage("odom", 1.0, 2.0, 0.3);
  nan_odom.pose.pose.position.x = std::nan("");
  nav_msgs_msg_dds__Odometry_ zero_quaternion = OdomMessage("odom", 1.0, 2.0, 0.3);
  zero_quaternion.pose.pose.orientation = {};
  dropped = 0;
  for (const auto* m : {&nan_odom, &zero_quaternion}) {
    dds_write(odom, m);
    ASSERT_TRUE(WaitFor([&] { return robot->stats().dropped_odometry == dropped + 1; }));
    ++dropped;
  }
  EXPECT_EQ(robot->stats().scans, 1);
  EXPECT_EQ(robot->stats().odometry, 1);
  EXPECT_EQ(robot->LatestScan()->stamp, scan_stamp);
  EXPECT_EQ(robot->LatestScan()->scan.ranges, good);
  EXPECT_EQ(robot->LatestOdometry()->pose.x, 1.0);
}

TEST_F(Ros2RobotTest, OdometryInTheOdometryFrameIsTakenAndOtherFramesAreRefused) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(64);
  ASSERT_NE(robot, nullptr);
  Peer peer(64);
  const dds_entity_t w =
      peer.Writer(&nav_msgs_msg_dds__Odometry__desc, "rt/odom", EndpointQos::Reliable(10));
  ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(w, true) > 0; }));
  const nav_msgs_msg_dds__Odometry_ wrong = OdomMessage("map", 9.0, 9.0, 0.0);
  dds_write(w, &wrong);
  ASSERT_TRUE(WaitFor([&] { return robot->stats().dropped_odometry == 1; }));
  EXPECT_FALSE(robot->LatestOdometry().has_value());
  const nav_msgs_msg_dds__Odometry_ right = OdomMessage("/odom", 1.5, -2.0, 0.75);
  dds_write(w, &right);
  ASSERT_TRUE(WaitFor([&] { return robot->LatestOdometry().has_value(); }));
  const OdometryReading odom = *robot->LatestOdometry();
  EXPECT_EQ(odom.pose.x, 1.5);
  EXPECT_EQ(odom.pose.y, -2.0);
  EXPECT_NEAR(odom.pose.yaw, 0.75, 1e-12);
  EXPECT_EQ(odom.velocity.v, 0.4);
  EXPECT_EQ(odom.velocity.w, -0.1);
  EXPECT_NEAR(odom.stamp, robot->Now(), 0.1);
}

TEST_F(Ros2RobotTest, ALatchedGoalPublishedBeforeTheBridgeCameUpArrivesOnce) {
  Peer peer(65);
  const dds_entity_t latched = peer.Writer(&geometry_msgs_msg_dds__PoseStamped__desc,
                                           "rt/goal_pose", EndpointQos::Latched());
  const geometry_msgs_msg_dds__PoseStamped_ first = GoalMessage("odom", 3.0, 4.0, 11);
  ASSERT_EQ(dds_write(latched, &first), DDS_RETCODE_OK);
  std::unique_ptr<Ros2Robot> robot = MakeRobot(65);
  ASSERT_NE(robot, nullptr);
  ASSERT_TRUE(WaitFor([&] { return robot->LatestGoal().has_value(); }));
  EXPECT_EQ(robot->LatestGoal()->goal.x, 3.0);
  EXPECT_EQ(robot->LatestGoal()->sequence, 1u);
  // A goal from the latched writer now reaches all three goal readers: still one new goal.
  ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(latched, true) == 3; }));
  const geometry_msgs_msg_dds__PoseStamped_ second = GoalMessage("odom", 5.0, 6.0, 12);
  ASSERT_EQ(dds_write(latched, &second), DDS_RETCODE_OK);
  ASSERT_TRUE(WaitFor([&] { return robot->stats().duplicate_goals == 2; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(robot->stats().goals, 2);
  EXPECT_EQ(robot->LatestGoal()->sequence, 2u);
  EXPECT_EQ(robot->LatestGoal()->goal.y, 6.0);
}

TEST_F(Ros2RobotTest, AVolatileGoalAsRvizSendsItArrivesAndOtherFramesAreRefused) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(66);
  ASSERT_NE(robot, nullptr);
  Peer peer(66);
  // RViz2's "2D Goal Pose": reliable, volatile, depth 5.
  const dds_entity_t w = peer.Writer(&geometry_msgs_msg_dds__PoseStamped__desc, "rt/goal_pose",
                                     EndpointQos::Reliable(5));
  ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(w, true) > 0; }));
  const geometry_msgs_msg_dds__PoseStamped_ in_map = GoalMessage("map", 1.0, 1.0, 1);
  dds_write(w, &in_map);
  ASSERT_TRUE(WaitFor([&] { return robot->stats().dropped_goals == 1; }));
  const geometry_msgs_msg_dds__PoseStamped_ goal = GoalMessage("odom", -1.75, 5.9, 2);
  dds_write(w, &goal);
  ASSERT_TRUE(WaitFor([&] { return robot->LatestGoal().has_value(); }));
  EXPECT_EQ(robot->LatestGoal()->goal.x, -1.75);
  // The reliable and the best-effort volatile readers both have each sample: one goal, and
  // one refusal.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(robot->stats().goals, 1);
  EXPECT_EQ(robot->stats().dropped_goals, 1);
  EXPECT_EQ(robot->LatestGoal()->sequence, 1u);
  EXPECT_LE(robot->stats().duplicate_goals, 2);
}

TEST_F(Ros2RobotTest, ABestEffortGoalWriterIsHeardToo) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(85);
  ASSERT_NE(robot, nullptr);
  Peer peer(85);
  const dds_entity_t w = peer.Writer(&geometry_msgs_msg_dds__PoseStamped__desc, "rt/goal_pose",
                                     EndpointQos::SensorData(5));
  ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(w, true) == 1; }));  // the BE reader only
  int sec = 0;
  ASSERT_TRUE(WaitFor([&] {
    const geometry_msgs_msg_dds__PoseStamped_ goal = GoalMessage("odom", 7.0, 1.0, ++sec);
    dds_write(w, &goal);
    return robot->LatestGoal().has_value();
  }));
  EXPECT_EQ(robot->LatestGoal()->goal.x, 7.0);
  EXPECT_EQ(robot->stats().duplicate_goals, 0);
}

TEST_F(Ros2RobotTest, GoalReachedIsLatchedForAReaderThatJoinsLater) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(67);
  ASSERT_NE(robot, nullptr);
  Peer peer(67);
  const dds_entity_t w = peer.Writer(&geometry_msgs_msg_dds__PoseStamped__desc, "rt/goal_pose",
                                     EndpointQos::Reliable(5));
  ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(w, true) > 0; }));
  const geometry_msgs_msg_dds__PoseStamped_ goal = GoalMessage("odom", 2.5, -1.0, 42);
  dds_write(w, &goal);
  ASSERT_TRUE(WaitFor([&] { return robot->LatestGoal().has_value(); }));
  robot->ReportGoalReached(robot->LatestGoal()->sequence);
  robot->ReportGoalReached(robot->LatestGoal()->sequence);  // once per goal
  EXPECT_EQ(robot->stats().goals_reported, 1);
  const dds_entity_t late = peer.Reader(&geometry_msgs_msg_dds__PoseStamped__desc,
                                        "rt/goal_reached", EndpointQos::Latched());
  struct Got {
    double x = 0, y = 0;
    int sec = 0;
    std::string frame;
  };
  Got got;
  ASSERT_TRUE((TakeOne<geometry_msgs_msg_dds__PoseStamped_, Got>(
      late, &got, [](const geometry_msgs_msg_dds__PoseStamped_& m) {
        return Got{m.pose.position.x, m.pose.position.y, m.header.stamp.sec, m.header.frame_id};
      })));
  EXPECT_EQ(got.x, 2.5);
  EXPECT_EQ(got.y, -1.0);
  EXPECT_EQ(got.sec, 42);  // the goal as it was received, so a sender can match it
  EXPECT_EQ(got.frame, "odom");
}

TEST_F(Ros2RobotTest, CommandsAreReliableTwistsNonFiniteOnesZeroAndTheLastIsAStop) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(68);
  ASSERT_NE(robot, nullptr);
  Peer peer(68);
  const dds_entity_t r =
      peer.Reader(&geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel", EndpointQos::Reliable(10));
  ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(r, false) > 0; }));
  using V = std::vector<double>;
  const std::function<V(const geometry_msgs_msg_dds__Twist_&)> copy = [](const auto& t) {
    return V{t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
  };
  V got;
  robot->SendCommand({0.5, -0.25});
  ASSERT_TRUE((TakeOne<geometry_msgs_msg_dds__Twist_, V>(r, &got, copy)));
  EXPECT_EQ(got, (V{0.5, 0, 0, 0, 0, -0.25}));
  robot->SendCommand({std::numeric_limits<double>::quiet_NaN(), 1.0});
  ASSERT_TRUE((TakeOne<geometry_msgs_msg_dds__Twist_, V>(r, &got, copy)));
  EXPECT_EQ(got, V(6, 0.0));
  robot->SendCommand({0.7, 0.1});
  ASSERT_TRUE((TakeOne<geometry_msgs_msg_dds__Twist_, V>(r, &got, copy)));
  robot.reset();  // leaving: a zero command, delivered reliably
  ASSERT_TRUE((TakeOne<geometry_msgs_msg_dds__Twist_, V>(r, &got, copy)));
  EXPECT_EQ(got, V(6, 0.0));
}

TEST_F(Ros2RobotTest, StampedCommandsCarryTheWallClockAndFrameInTheNamespace) {
  Ros2RobotOptions o;
  o.ns = "/j100";
  o.cmd_vel_stamped = true;
  o.scan_topic = "sensors/lidar2d_0/scan";
  std::unique_ptr<Ros2Robot> robot = MakeRobot(69, o);
  ASSERT_NE(robot, nullptr);
  EXPECT_EQ(robot->topics().cmd_vel, "rt/j100/cmd_vel");
  EXPECT_EQ(robot->topics().scan, "rt/j100/sensors/lidar2d_0/scan");
  EXPECT_EQ(robot->topics().goal_reached, "rt/j100/goal_reached");
  Peer peer(69);
  const dds_entity_t r = peer.Reader(&geometry_msgs_msg_dds__TwistStamped__desc, "rt/j100/cmd_vel",
                                     EndpointQos::Reliable(10));
  ASSERT_TRUE(WaitFor([&] { return ros2::MatchedCount(r, false) > 0; }));
  struct Got {
    double v = 0, w = 0, stamp = 0;
    std::string frame;
  };
  Got got;
  robot->SendCommand({0.3, 0.2});
  ASSERT_TRUE((TakeOne<geometry_msgs_msg_dds__TwistStamped_, Got>(
      r, &got, [](const geometry_msgs_msg_dds__TwistStamped_& m) {
        return Got{m.twist.linear.x, m.twist.angular.z,
                   m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, m.header.frame_id};
      })));
  EXPECT_EQ(got.v, 0.3);
  EXPECT_EQ(got.w, 0.2);
  EXPECT_EQ(got.frame, "base_link");
  const double wall =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(got.stamp, wall, 2.0);
}

TEST_F(Ros2RobotTest, AnotherDomainIsNotHeard) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(80);
  ASSERT_NE(robot, nullptr);
  Peer other(81);
  const dds_entity_t w =
      other.Writer(&nav_msgs_msg_dds__Odometry__desc, "rt/odom", EndpointQos::Reliable(10));
  const nav_msgs_msg_dds__Odometry_ odom = OdomMessage("odom", 1.0, 1.0, 0.0);
  for (int i = 0; i < 20; ++i) {
    dds_write(w, &odom);
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  EXPECT_EQ(ros2::MatchedCount(w, true), 0);
  EXPECT_FALSE(robot->LatestOdometry().has_value());
}

TEST_F(Ros2RobotTest, TheDomainComesFromRosDomainIdUnlessConfigured) {
  setenv("ROS_DOMAIN_ID", "82", 1);
  absl::StatusOr<std::unique_ptr<Ros2Robot>> from_env = Ros2Robot::Create({});
  ASSERT_TRUE(from_env.ok()) << from_env.status();
  EXPECT_EQ((*from_env)->topics().domain, 82u);
  EXPECT_NE((*from_env)->Name().find("domain 82"), std::string::npos);
  Ros2RobotOptions o;
  o.domain_id = 83;
  absl::StatusOr<std::unique_ptr<Ros2Robot>> configured = Ros2Robot::Create(o);
  ASSERT_TRUE(configured.ok()) << configured.status();
  EXPECT_EQ((*configured)->topics().domain, 83u);
  setenv("ROS_DOMAIN_ID", "300", 1);
  absl::StatusOr<std::unique_ptr<Ros2Robot>> bad = Ros2Robot::Create({});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("ROS_DOMAIN_ID"), std::string::npos) << bad.status();
  unsetenv("ROS_DOMAIN_ID");
}

TEST_F(Ros2RobotTest, BadOptionsAreRefusedNamingTheField) {
  struct Case {
    std::function<void(Ros2RobotOptions*)> change;
    const char* message;
  };
  const Case cases[] = {
      {[](Ros2RobotOptions* o) { o->scan_topic = "bad name"; }, "scan_topic"},
      {[](Ros2RobotOptions* o) { o->goal_topic = "a//b"; }, "goal_topic"},
      {[](Ros2RobotOptions* o) { o->cmd_vel_topic = "cmd_vel/"; }, "cmd_vel_topic"},
      {[](Ros2RobotOptions* o) { o->goal_reached_topic = ""; }, "goal_reached_topic"},
      {[](Ros2RobotOptions* o) { o->ns = "relative"; }, "namespace"},
      {[](Ros2RobotOptions* o) { o->ns = "/9lives"; }, "namespace"},
      {[](Ros2RobotOptions* o) { o->laser_mount.yaw = std::nan(""); }, "laser_mount"},
      {[](Ros2RobotOptions* o) { o->domain_id = 233; }, "domain_id"},
      {[](Ros2RobotOptions* o) { o->domain_id = -2; }, "domain_id"},
      {[](Ros2RobotOptions* o) {
         o->cmd_vel_stamped = true;
         o->cmd_vel_frame = "";
       },
       "cmd_vel_frame"},
  };
  for (const Case& c : cases) {
    Ros2RobotOptions o;
    c.change(&o);
    absl::StatusOr<std::unique_ptr<Ros2Robot>> robot = Ros2Robot::Create(o);
    ASSERT_FALSE(robot.ok()) << c.message;
    EXPECT_EQ(robot.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(robot.status().message().find(c.message), std::string::npos) << robot.status();
  }
}

TEST_F(Ros2RobotTest, WaitUntilSleepsAndIsCancelledByRequestStop) {
  std::unique_ptr<Ros2Robot> robot = MakeRobot(84);
  ASSERT_NE(robot, nullptr);
  const double t0 = robot->Now();
  ASSERT_TRUE(robot->WaitUntil(t0 + 0.1).ok());
  EXPECT_GE(robot->Now(), t0 + 0.1);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    robot->RequestStop();
  });
  const absl::Status s = robot->WaitUntil(robot->Now() + 10.0);
  stopper.join();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled);
  EXPECT_LT(robot->Now(), t0 + 2.0);
}

}  // namespace
}  // namespace mirage::robot_bridge
