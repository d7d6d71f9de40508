#include "robot_bridge/sim_robot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/planning/dwa_planner.h"
#include "tests/support/barn_dir.h"

namespace mirage::robot_bridge {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string WorldPath(int index) {
  return absl::StrFormat("%s/worlds/world_%03d.txt", testing::BarnDir(), index);
}
std::string WallsPath() { return testing::BarnDir() + "/containment_walls.txt"; }

// An open world: start at the origin facing +y, goal 10 m ahead, optional cylinders.
sim::BarnWorld OpenWorld(std::vector<geometry::Circle> obstacles = {}) {
  sim::BarnWorld w;
  w.index = 900;
  w.start = {0.0, 0.0, M_PI / 2};
  w.goal = {0.0, 10.0};
  w.goal_tolerance = 1.0;
  w.time_limit = 100.0;
  w.optimal_time_official = 5.0;
  w.obstacles = std::move(obstacles);
  return w;
}

std::unique_ptr<SimRobot> Make(sim::BarnWorld world, const SimRobotOptions& options = {}) {
  absl::StatusOr<std::unique_ptr<SimRobot>> robot = SimRobot::Create(std::move(world), options);
  EXPECT_TRUE(robot.ok()) << robot.status();
  return robot.ok() ? *std::move(robot) : nullptr;
}

// The bridge's view of one step, as sim::RunEpisode hands it to a controller.
sim::Observation Observe(SimRobot& robot) {
  sim::Observation obs;
  const std::optional<ScanReading> scan = robot.LatestScan();
  const std::optional<OdometryReading> odom = robot.LatestOdometry();
  const std::optional<GoalReading> goal = robot.LatestGoal();
  EXPECT_TRUE(scan.has_value() && odom.has_value() && goal.has_value());
  EXPECT_EQ(scan->stamp, robot.Now());
  EXPECT_EQ(odom->stamp, robot.Now());
  obs.t = scan->stamp;
  obs.ranges = scan->scan.ranges;
  obs.pose = odom->pose;
  obs.velocity = odom->velocity;
  obs.goal = goal->goal;
  return obs;
}

// Drives 'robot' as the bridge's control loop does until the run is over. 'accumulate': the
// next wake-up is the previous one plus a period (the control loop's clock) rather than
// Now() + period.
void Drive(SimRobot& robot, const sim::Controller& controller, bool accumulate = false) {
  double next = robot.Now();
  while (!robot.Finished()) {
    robot.SendCommand(controller(Observe(robot)));
    next = accumulate ? next + robot.period() : robot.Now() + robot.period();
    ASSERT_TRUE(robot.WaitUntil(next).ok());
  }
}

void ExpectSameResult(const sim::EpisodeResult& a, const sim::EpisodeResult& b) {
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.collision, b.collision);
  EXPECT_EQ(a.timeout, b.timeout);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.score_4_8, b.score_4_8);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t k = 0; k < a.trajectory.size(); ++k) {
    ASSERT_EQ(a.trajectory[k].t, b.trajectory[k].t) << k;
    ASSERT_EQ(a.trajectory[k].x, b.trajectory[k].x) << k;
    ASSERT_EQ(a.trajectory[k].y, b.trajectory[k].y) << k;
    ASSERT_EQ(a.trajectory[k].yaw, b.trajectory[k].yaw) << k;
  }
}

// DWA towards the goal on the raw scan: a real planner whose commands follow the noisy ranges.
sim::Controller DwaController(const planning::DwaPlanner& planner,
                              const geometry::LidarSpec& lidar) {
  return [&planner, lidar](const sim::Observation& obs) {
    planning::PlanInput input;
    input.scan.layout = lidar;
    input.scan.ranges = obs.ranges;
    input.goal = obs.pose.InverseTransform(obs.goal);
    input.velocity = obs.velocity;
    absl::StatusOr<planning::PlanOutput> out = planner.Plan(input);
    return out.ok() ? out->cmd : robot::Twist{};
  };
}

TEST(SimRobotTest, LoadsABarnWorldAndReportsItsStart) {
  SimRobotOptions options;
  absl::StatusOr<std::unique_ptr<SimRobot>> robot =
      SimRobot::FromWorldFile(WorldPath(1), WallsPath(), options);
  ASSERT_TRUE(robot.ok()) << robot.status();
  SimRobot& r = **robot;
  EXPECT_EQ(r.Name(), "sim (BARN world 1)");
  EXPECT_EQ(r.Now(), 0.0);
  EXPECT_FALSE(r.Finished());
  const std::optional<ScanReading> scan = r.LatestScan();
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->stamp, 0.0);
  EXPECT_EQ(scan->scan.layout.beams, options.episode.lidar.beams);
  EXPECT_EQ(static_cast<int>(scan->scan.ranges.size()), options.episode.lidar.beams);
  const std::optional<OdometryReading> odom = r.LatestOdometry();
  ASSERT_TRUE(odom.has_value());
  EXPECT_EQ(odom->pose.x, r.world().start.x);
  EXPECT_EQ(odom->pose.y, r.world().start.y);
  EXPECT_EQ(odom->velocity.v, 0.0);
  const std::optional<GoalReading> goal = r.LatestGoal();
  ASSERT_TRUE(goal.has_value());
  EXPECT_EQ(goal->sequence, 1u);
  EXPECT_EQ(goal->goal.x, r.world().goal.x);
  EXPECT_EQ(goal->goal.y, r.world().goal.y);
}

TEST(SimRobotTest, RefusesMissingFilesAndBadOptions) {
  EXPECT_FALSE(SimRobot::FromWorldFile("/nonexistent/world.txt", WallsPath(), {}).ok());
  SimRobotOptions options;
  options.real_time_factor = 0.0;
  EXPECT_EQ(SimRobot::Create(OpenWorld(), options).status().code(),
            absl::StatusCode::kInvalidArgument);
  options = SimRobotOptions{};
  options.episode.control_period = -1.0;
  EXPECT_EQ(SimRobot::Create(OpenWorld(), options).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::unique_ptr<SimRobot> robot = Make(OpenWorld());
  EXPECT_EQ(robot->WaitUntil(std::numeric_limits<double>::quiet_NaN()).code(),
            absl::StatusCode::kInvalidArgument);
}

// Heads for the goal, swerving by the noisy ranges on either side: fast, and crashes often.
robot::Twist Swerve(const sim::Observation& o) {
  double left = 0.0, right = 0.0;
  const size_t n = o.ranges.size();
  for (size_t i = 0; i < n; ++i) {
    const double r = std::isfinite(o.ranges[i]) ? std::min<double>(o.ranges[i], 5.0) : 5.0;
    (i < n / 2 ? right : left) += 1.0 / r;
  }
  const double heading = std::atan2(o.goal.y - o.pose.y, o.goal.x - o.pose.x) - o.pose.yaw;
  return {1.5, 2.0 * std::atan2(std::sin(heading), std::cos(heading)) + 0.01 * (right - left)};
}

TEST(SimRobotTest, DrivingItLikeTheBridgeGivesRunEpisodesResultBitForBit) {
  SimRobotOptions options;
  const planning::DwaPlanner planner(planning::DwaConfig{}, options.episode.lidar);
  const sim::Controller dwa = DwaController(planner, options.episode.lidar);
  int successes = 0, collisions = 0;
  for (int index : {1, 50, 100}) {
    absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(WorldPath(index), WallsPath());
    ASSERT_TRUE(world.ok()) << world.status();
    for (uint64_t seed : {1u, 5u}) {
      for (const sim::Controller& controller : {dwa, sim::Controller(Swerve)}) {
        SCOPED_TRACE(absl::StrFormat("world %d seed %d", index, seed));
        options.episode.seed = seed;
        const sim::EpisodeResult direct = sim::RunEpisode(*world, options.episode, controller);
        for (bool accumulate : {false, true}) {
          std::unique_ptr<SimRobot> robot = Make(*world, options);
          Drive(*robot, controller, accumulate);
          ExpectSameResult(direct, robot->result());
        }
        successes += direct.success ? 1 : 0;
        collisions += direct.collision ? 1 : 0;
      }
    }
  }
  // The comparison covers runs that end both ways.
  EXPECT_GT(successes, 0);
  EXPECT_GT(collisions, 0);
}

TEST(SimRobotTest, ScanDropoutStopsTheScanStampWhileThePhysicsGoesOn) {
  SimRobotOptions options;
  options.scan_dropout_after_s = 0.5;
  std::unique_ptr<SimRobot> robot = Make(OpenWorld(), options);
  robot->SendCommand({0.5, 0.0});
  ASSERT_TRUE(robot->WaitUntil(0.5).ok());
  const double last = robot->LatestScan()->stamp;
  EXPECT_NEAR(last, 0.5, 1e-9);
  ASSERT_TRUE(robot->WaitUntil(2.0).ok());
  EXPECT_NEAR(robot->Now(), 2.0, 1e-9);
  EXPECT_EQ(robot->LatestScan()->stamp, last) << "no scan after 0.5 s";
  EXPECT_EQ(robot->LatestOdometry()->stamp, robot->Now()) << "odometry keeps coming";
  EXPECT_GT(robot->LatestOdometry()->pose.y, 0.5);
}

TEST(SimRobotTest, OdometryDropoutStopsTheOdometryStamp) {
  SimRobotOptions options;
  options.odom_dropout_after_s = 0.3;
  std::unique_ptr<SimRobot> robot = Make(OpenWorld(), options);
  robot->SendCommand({0.5, 0.0});
  ASSERT_TRUE(robot->WaitUntil(1.0).ok());
  EXPECT_NEAR(robot->LatestOdometry()->stamp, 0.3, 1e-9);
  EXPECT_EQ(robot->LatestScan()->stamp, robot->Now());
}

TEST(SimRobotTest, WaitUntilStopsOnTheNearestStep) {
  std::unique_ptr<SimRobot> robot = Make(OpenWorld());
  ASSERT_TRUE(robot->WaitUntil(0.0).ok());
  EXPECT_EQ(robot->Now(), 0.0);
  ASSERT_TRUE(robot->WaitUntil(0.07).ok());  // 0.05 is nearer than 0.10
  EXPECT_NEAR(robot->Now(), 0.05, 1e-12);
  ASSERT_TRUE(robot->WaitUntil(0.08).ok());  // 0.10 is nearer than 0.05
  EXPECT_NEAR(robot->Now(), 0.10, 1e-12);
  EXPECT_EQ(robot->result().steps, 2);
}

// A command that comes back across a simulated network mid-period takes over at the next
// sub-step boundary, the one before holding until then - sim::Episode's mid-period switch.
TEST(SimRobotTest, ACommandSentForLaterTakesOverAtItsSubStep) {
  const robot::Twist before{0.6, 0.0}, after{0.2, 1.0};
  std::unique_ptr<SimRobot> robot = Make(OpenWorld());
  ASSERT_NE(robot, nullptr);
  sim::Episode reference(OpenWorld(), robot->options().episode);
  robot->SendCommand(before);
  reference.Step(before);
  ASSERT_TRUE(robot->WaitUntil(robot->period()).ok());
  const double t = robot->Now();
  robot->SendCommandAt(after, t + 0.023);  // 23 ms into the period: from sub-step 5 of 10 on
  EXPECT_EQ(reference.SubstepAt(0.023), 5);
  reference.Step(before, 5, after);
  ASSERT_TRUE(robot->WaitUntil(t + robot->period()).ok());
  EXPECT_EQ(robot->result().trajectory.size(), reference.result().trajectory.size());
  EXPECT_EQ(robot->result().trajectory.back().x, reference.result().trajectory.back().x);
  EXPECT_EQ(robot->result().trajectory.back().y, reference.result().trajectory.back().y);
  EXPECT_EQ(robot->last_command().w, after.w) << "it holds from then on";
  // A time that has passed (or is not one) takes effect at once; a later SendCommand wins.
  robot->SendCommandAt(before, t);
  EXPECT_EQ(robot->last_command().v, before.v);
  robot->SendCommandAt(after, robot->Now() + 0.01);
  robot->SendCommand(robot::Twist{});
  ASSERT_TRUE(robot->WaitUntil(robot->Now() + robot->period()).ok());
  EXPECT_EQ(robot->last_command().v, 0.0);
  EXPECT_EQ(robot->last_command().w, 0.0);
}

TEST(SimRobotTest, RealTimePacesThePhysicsByTheWallClock) {
  SimRobotOptions options;
  options.real_time = true;
  std::unique_ptr<SimRobot> robot = Make(OpenWorld(), options);
  const Clock::time_point start = Clock::now();
  ASSERT_TRUE(robot->WaitUntil(robot->Now() + 0.2).ok());
  const double wall = SecondsSince(start);
  EXPECT_NEAR(robot->Now(), 0.2, 1e-9);
  EXPECT_GE(wall, 0.18);
  EXPECT_LT(wall, 2.0);
}

TEST(SimRobotTest, RealTimeKeepsMovingWhileTheBridgeIsBusy) {
  // A slow cycle does not hold the world: the next look at the clock finds it moved on.
  SimRobotOptions options;
  options.real_time = true;
  std::unique_ptr<SimRobot> robot = Make(OpenWorld(), options);
  EXPECT_EQ(robot->Now(), 0.0);  // starts the wall clock
  robot->SendCommand({1.0, 0.0});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_GE(robot->Now(), 0.25);
  EXPECT_GT(robot->LatestOdometry()->pose.y, 0.01);
  EXPECT_EQ(robot->LatestScan()->stamp, robot->Now());
}

TEST(SimRobotTest, RealTimeFactorRunsFaster) {
  SimRobotOptions options;
  options.real_time = true;
  options.real_time_factor = 4.0;
  std::unique_ptr<SimRobot> robot = Make(OpenWorld(), options);
  const Clock::time_point start = Clock::now();
  ASSERT_TRUE(robot->WaitUntil(robot->Now() + 0.8).ok());
  const double wall = SecondsSince(start);
  EXPECT_GE(wall, 0.18);
  EXPECT_LT(wall, 0.6);
}

TEST(SimRobotTest, RequestStopCancelsAWait) {
  SimRobotOptions options;
  options.real_time = true;
  std::unique_ptr<SimRobot> robot = Make(OpenWorld(), options);
  std::thread stopper([&robot] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    robot->RequestStop();
  });
  const Clock::time_point start = Clock::now();
  EXPECT_EQ(robot->WaitUntil(50.0).code(), absl::StatusCode::kCancelled);
  stopper.join();
  EXPECT_LT(SecondsSince(start), 1.0);
  EXPECT_FALSE(robot->Finished());
  EXPECT_EQ(robot->WaitUntil(60.0).code(), absl::StatusCode::kCancelled);
}

TEST(SimRobotTest, DrivingIntoACylinderFinishesAsACollision) {
  std::unique_ptr<SimRobot> robot = Make(OpenWorld({{{0.0, 3.0}, 0.2}}));
  robot->SendCommand({1.0, 0.0});
  ASSERT_TRUE(robot->WaitUntil(20.0).ok()) << "returns when the run ends";
  EXPECT_TRUE(robot->Finished());
  EXPECT_TRUE(robot->result().collision);
  EXPECT_FALSE(robot->result().success);
  EXPECT_LT(robot->Now(), 5.0);
  const double end = robot->Now();
  EXPECT_EQ(robot->WaitUntil(end + 1.0).code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(robot->Now(), end);
  EXPECT_EQ(robot->LatestOdometry()->stamp, end) << "the readings at the end";
}

TEST(SimRobotTest, DrivingToTheGoalFinishesAsASuccess) {
  std::unique_ptr<SimRobot> robot = Make(OpenWorld());
  Drive(*robot, [](const sim::Observation& o) {
    // Turns towards the goal at 1 m/s.
    const double heading = std::atan2(o.goal.y - o.pose.y, o.goal.x - o.pose.x) - o.pose.yaw;
    return robot::Twist{1.0, 2.0 * std::atan2(std::sin(heading), std::cos(heading))};
  });
  EXPECT_TRUE(robot->Finished());
  EXPECT_TRUE(robot->result().success);
  EXPECT_GT(robot->result().score, 0.0);
  EXPECT_NEAR(robot->result().time, 9.25 - std::sqrt(0.1), 0.05);
  robot->ReportGoalReached(1);
  EXPECT_EQ(robot->goal_reached_sequence(), 1u);
}

TEST(SimRobotTest, StandingStillTimesOut) {
  sim::BarnWorld world = OpenWorld();
  world.time_limit = 1.0;
  std::unique_ptr<SimRobot> robot = Make(world);
  robot->SendCommand({std::numeric_limits<double>::quiet_NaN(), 0.0});  // taken as zero
  ASSERT_TRUE(robot->WaitUntil(10.0).ok());
  EXPECT_TRUE(robot->Finished());
  EXPECT_TRUE(robot->result().timeout);
  EXPECT_EQ(robot->last_command().v, 0.0);
  EXPECT_EQ(robot->LatestOdometry()->pose.y, 0.0);
}

}  // namespace
}  // namespace mirage::robot_bridge
