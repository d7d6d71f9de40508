// RosRobot against a real ROS master (started by ros_robot_test.sh, which sets ROS_MASTER_URI):
// the other ends of its topics are publishers and subscribers of this process.

#include "robot_bridge/ros/ros_robot.h"

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/spinner.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "robot_bridge/ros/ros_convert.h"
#include "tests/robot_bridge/ros_test_support.h"

namespace mirage::robot_bridge {
namespace {

// The other side of the topics: a node handle of this process on its own queue and thread.
class RosRobotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ns_ = std::string("/") + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    options_ = Topics(ns_);
    options_.laser_mount = {0.1, 0.0, 0.0};
    absl::StatusOr<std::unique_ptr<RosRobot>> robot = RosRobot::Create(options_, kNode);
    ASSERT_TRUE(robot.ok()) << robot.status();
    robot_ = std::move(*robot);
    peer_ = std::make_unique<ros::NodeHandle>();
    peer_->setCallbackQueue(&queue_);
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
  }
  void TearDown() override {
    if (spinner_) spinner_->stop();
    subscribers_.clear();
    peer_.reset();
    robot_.reset();
  }

  // A publisher on 'topic' that the robot has subscribed to.
  template <typename M>
  ros::Publisher Advertise(const std::string& topic) {
    ros::Publisher pub = peer_->advertise<M>(ns_ + "/" + topic, 10);
    EXPECT_TRUE(WaitFor([&] { return pub.getNumSubscribers() > 0; })) << topic;
    return pub;
  }
  template <typename M>
  void Subscribe(const std::string& topic, Inbox<M>* inbox) {
    subscribers_.push_back(peer_->subscribe(ns_ + "/" + topic, 10, &Inbox<M>::On, inbox));
  }

  std::string ns_;
  RosRobotOptions options_;
  std::unique_ptr<RosRobot> robot_;
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::NodeHandle> peer_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::vector<ros::Subscriber> subscribers_;
};

geometry_msgs::PoseStamped Goal(const std::string& frame, double x, double y) {
  geometry_msgs::PoseStamped goal;
  goal.header.frame_id = frame;
  goal.header.stamp = ros::Time(1234, 5678);
  goal.pose.position.x = x;
  goal.pose.position.y = y;
  goal.pose.orientation.w = 1.0;
  return goal;
}

TEST_F(RosRobotTest, ReadsScanOdometryAndGoal) {
  EXPECT_FALSE(robot_->LatestScan().has_value());
  EXPECT_FALSE(robot_->LatestOdometry().has_value());
  EXPECT_FALSE(robot_->LatestGoal().has_value());
  EXPECT_EQ(robot_->Name(), std::string("ros:/") + kNode);

  ros::Publisher scan_pub = Advertise<sensor_msgs::LaserScan>("scan");
  const geometry::LidarSpec ust = geometry::LidarSpec::Ust10lx(30.0);
  sensor_msgs::LaserScan scan;
  scan.header.frame_id = "laser";
  ScanToMessage(ust, std::vector<float>(720, 2.0f), &scan);
  scan.ranges[3] = std::numeric_limits<float>::quiet_NaN();
  const double before = robot_->Now();
  scan_pub.publish(scan);
  ASSERT_TRUE(WaitFor([&] { return robot_->LatestScan().has_value(); }));
  const double after = robot_->Now();
  const ScanReading reading = *robot_->LatestScan();
  EXPECT_GE(reading.stamp, before);  // stamped on arrival, on Now()'s clock
  EXPECT_LE(reading.stamp, after);
  EXPECT_EQ(reading.scan.layout.beams, 720);
  EXPECT_NEAR(reading.scan.layout.angle_min, ust.angle_min, 1e-6);
  EXPECT_NEAR(reading.scan.layout.AngleMax(), double{scan.angle_max}, 1e-9);
  EXPECT_EQ(reading.scan.layout.mount.x, 0.1);
  ASSERT_EQ(reading.scan.ranges.size(), 720u);
  EXPECT_EQ(reading.scan.ranges[0], 2.0f);
  EXPECT_TRUE(std::isinf(reading.scan.ranges[3]));

  scan.ranges.clear();  // unusable: dropped, the previous reading stays
  scan_pub.publish(scan);
  ASSERT_TRUE(WaitFor([&] { return robot_->stats().dropped_scans == 1; }));
  EXPECT_EQ(robot_->LatestScan()->stamp, reading.stamp);

  ros::Publisher odom_pub = Advertise<nav_msgs::Odometry>("odom");
  nav_msgs::Odometry odom;
  odom.header.frame_id = "odom";
  odom.child_frame_id = "base_link";
  odom.pose.pose.position.x = 1.0;
  odom.pose.pose.position.y = 2.0;
  odom.pose.pose.orientation = QuaternionFromYaw(0.5);
  odom.twist.twist.linear.x = 0.3;
  odom.twist.twist.angular.z = -0.2;
  odom_pub.publish(odom);
  ASSERT_TRUE(WaitFor([&] { return robot_->LatestOdometry().has_value(); }));
  const OdometryReading o = *robot_->LatestOdometry();
  EXPECT_EQ(o.pose.x, 1.0);
  EXPECT_EQ(o.pose.y, 2.0);
  EXPECT_NEAR(o.pose.yaw, 0.5, 1e-12);
  EXPECT_EQ(o.velocity.v, 0.3);
  EXPECT_EQ(o.velocity.w, -0.2);
  odom.header.frame_id = "map";  // not the odometry frame: dropped
  odom.pose.pose.position.x = 7.0;
  odom_pub.publish(odom);
  ASSERT_TRUE(WaitFor([&] { return robot_->stats().dropped_odometry == 1; }));
  EXPECT_EQ(robot_->LatestOdometry()->pose.x, 1.0);

  ros::Publisher goal_pub = Advertise<geometry_msgs::PoseStamped>("move_base_simple/goal");
  goal_pub.publish(Goal("odom", 3.0, 4.0));
  ASSERT_TRUE(WaitFor([&] { return robot_->LatestGoal().has_value(); }));
  EXPECT_EQ(robot_->LatestGoal()->sequence, 1u);
  EXPECT_EQ(robot_->LatestGoal()->goal.x, 3.0);
  EXPECT_EQ(robot_->LatestGoal()->goal.y, 4.0);
  goal_pub.publish(Goal("/odom", 3.0, 4.0));  // the same place again: a new goal (tf1 name)
  ASSERT_TRUE(WaitFor([&] { return robot_->LatestGoal()->sequence == 2; }));
  goal_pub.publish(Goal("map", 9.0, 9.0));
  goal_pub.publish(Goal("odom", std::nan(""), 1.0));
  ASSERT_TRUE(WaitFor([&] { return robot_->stats().dropped_goals == 2; }));
  EXPECT_EQ(robot_->LatestGoal()->sequence, 2u);
  EXPECT_EQ(robot_->LatestGoal()->goal.x, 3.0);

  const RosRobot::Stats stats = robot_->stats();
  EXPECT_EQ(stats.scans, 1);
  EXPECT_EQ(stats.odometry, 1);
  EXPECT_EQ(stats.goals, 2);
}

TEST_F(RosRobotTest, AnyFrameWhenNoOdometryFrameIsSet) {
  robot_.reset();
  options_.odom_frame.clear();
  absl::StatusOr<std::unique_ptr<RosRobot>> robot = RosRobot::Create(options_, kNode);
  ASSERT_TRUE(robot.ok()) << robot.status();
  robot_ = std::move(*robot);
  ros::Publisher goal_pub = Advertise<geometry_msgs::PoseStamped>("move_base_simple/goal");
  goal_pub.publish(Goal("anything", 1.0, 2.0));
  ASSERT_TRUE(WaitFor([&] { return robot_->LatestGoal().has_value(); }));
  EXPECT_EQ(robot_->LatestGoal()->goal.y, 2.0);
}

TEST_F(RosRobotTest, CommandsAndGoalReachedArrive) {
  Inbox<geometry_msgs::Twist> cmd;
  Subscribe("cmd_vel", &cmd);
  // The first commands may go out before the subscription is connected: repeat until one lands.
  ASSERT_TRUE(WaitFor([&] {
    robot_->SendCommand({0.4, -0.1});
    return cmd.size() > 0;
  }));
  const geometry_msgs::Twist t = cmd.back();
  EXPECT_EQ(t.linear.x, 0.4);
  EXPECT_EQ(t.angular.z, -0.1);
  EXPECT_EQ(t.linear.y, 0.0);
  EXPECT_EQ(t.angular.x, 0.0);
  // Non-finite: sent as zero (repeats of the first command may still be on their way).
  robot_->SendCommand({std::nan(""), 1.0});
  ASSERT_TRUE(WaitFor([&] { return cmd.back().linear.x == 0.0; }));
  EXPECT_EQ(cmd.back().angular.z, 0.0);

  ros::Publisher goal_pub = Advertise<geometry_msgs::PoseStamped>("move_base_simple/goal");
  goal_pub.publish(Goal("odom", 5.0, -1.0));
  ASSERT_TRUE(WaitFor([&] { return robot_->LatestGoal().has_value(); }));
  robot_->ReportGoalReached(robot_->LatestGoal()->sequence);
  robot_->ReportGoalReached(robot_->LatestGoal()->sequence);  // once per goal
  robot_->ReportGoalReached(99);                              // never received: not published
  Inbox<geometry_msgs::PoseStamped> reached;
  Subscribe("goal_reached", &reached);  // latched: arrives though subscribed afterwards
  ASSERT_TRUE(WaitFor([&] { return reached.size() > 0; }));
  const geometry_msgs::PoseStamped r = reached.back();
  EXPECT_EQ(r.header.frame_id, "odom");
  EXPECT_EQ(r.header.stamp, ros::Time(1234, 5678));
  EXPECT_EQ(r.pose.position.x, 5.0);
  EXPECT_EQ(r.pose.position.y, -1.0);
  EXPECT_EQ(robot_->stats().goals_reported, 1);  // published once: the repeat and 99 are not
  // roscpp may hand a latched message to a subscriber of the same process twice (its local link
  // and the latch on connecting race; seen once in CI), so what arrives is checked by content:
  // only the reached goal, never anything for 99.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::vector<geometry_msgs::PoseStamped> all = reached.all();
  EXPECT_LE(all.size(), 2u);
  for (const geometry_msgs::PoseStamped& m : all) {
    EXPECT_EQ(m.pose.position.x, 5.0);
    EXPECT_EQ(m.pose.position.y, -1.0);
  }

  // Going away sends a zero command.
  robot_->SendCommand({0.5, 0.0});
  ASSERT_TRUE(WaitFor([&] { return cmd.back().linear.x == 0.5; }));
  robot_.reset();
  ASSERT_TRUE(WaitFor([&] { return cmd.back().linear.x == 0.0; }, 2.0));
}

TEST_F(RosRobotTest, WaitUntilSleeps) {
  const double t0 = robot_->Now();
  ASSERT_TRUE(robot_->WaitUntil(t0 + 0.2).ok());
  const double t1 = robot_->Now();
  EXPECT_GE(t1, t0 + 0.2);
  EXPECT_LT(t1, t0 + 0.4);
  ASSERT_TRUE(robot_->WaitUntil(t0).ok());  // in the past: at once
  EXPECT_LT(robot_->Now() - t1, 0.05);
}

TEST_F(RosRobotTest, OptionsAndOneNodePerProcess) {
  RosRobotOptions bad = Topics("/x");
  bad.scan_topic = "has space";
  EXPECT_EQ(bad.Validate().code(), absl::StatusCode::kInvalidArgument);
  bad = Topics("/x");
  bad.goal_queue = 0;
  EXPECT_EQ(bad.Validate().code(), absl::StatusCode::kInvalidArgument);
  bad = Topics("/x");
  bad.laser_mount.yaw = std::nan("");
  EXPECT_EQ(bad.Validate().code(), absl::StatusCode::kInvalidArgument);
  bad = Topics("/x");
  bad.master_timeout_s = 0.0;
  EXPECT_EQ(RosRobot::Create(bad, kNode).status().code(), absl::StatusCode::kInvalidArgument);

  // One robot at a time, and the node keeps its name.
  EXPECT_EQ(RosRobot::Create(Topics("/x"), kNode).status().code(),
            absl::StatusCode::kFailedPrecondition);
  robot_.reset();
  EXPECT_EQ(RosRobot::Create(Topics("/x"), "another_name").status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(RosRobot::Create(Topics("/x"), kNode).ok());
}

// Run by the script with ROS_MASTER_URI at a port where nothing listens.
TEST(RosRobotNoMasterTest, FailsClearlyInsteadOfWaiting) {
  const char* dead = std::getenv("MIRAGE_ROS_TEST_DEAD_MASTER");
  if (dead == nullptr) GTEST_SKIP() << "run by ros_robot_test.sh without a master";
  setenv("ROS_MASTER_URI", dead, 1);
  RosRobotOptions options;
  options.master_timeout_s = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  absl::Status s = RosRobot::Create(options, kNode).status();
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
  EXPECT_NE(s.message().find(dead), std::string::npos) << s;
  EXPECT_GE(waited, 1.0);
  EXPECT_LT(waited, 5.0);
}

// Run by the script in a process of its own: the node shuts down (as on SIGINT or `rosnode
// kill`) while the robot waits.
TEST(RosRobotShutdownTest, WaitUntilIsCancelled) {
  if (std::getenv("MIRAGE_ROS_TEST_SHUTDOWN") == nullptr) {
    GTEST_SKIP() << "run by ros_robot_test.sh in a process of its own";
  }
  absl::StatusOr<std::unique_ptr<RosRobot>> robot = RosRobot::Create(Topics("/down"), kNode);
  ASSERT_TRUE(robot.ok()) << robot.status();
  const double t0 = (*robot)->Now();
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ros::requestShutdown();
  });
  const absl::Status s = (*robot)->WaitUntil(t0 + 30.0);
  stopper.join();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled) << s;
  EXPECT_LT((*robot)->Now() - t0, 2.0);
  EXPECT_EQ((*robot)->WaitUntil(t0).code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace mirage::robot_bridge
