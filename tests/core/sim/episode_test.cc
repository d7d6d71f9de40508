#include "core/sim/episode.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/atomic_file.h"
#include "tests/support/temp_dir.h"

namespace mirage::sim {
namespace {

// An open world: start at the origin facing +y, goal 10 m ahead, optional cylinders.
BarnWorld OpenWorld(std::vector<geometry::Circle> obstacles = {}) {
  BarnWorld w;
  w.start = {0.0, 0.0, M_PI / 2};
  w.goal = {0.0, 10.0};
  w.goal_tolerance = 1.0;
  w.time_limit = 100.0;
  w.optimal_time_official = 5.0;
  w.obstacles = std::move(obstacles);
  return w;
}

Controller Constant(double v, double w = 0.0) {
  return [v, w](const Observation&) { return robot::Twist{v, w}; };
}

TEST(EpisodeTest, DrivingStraightToTheGoalSucceedsWithTheBarnTime) {
  const EpisodeResult r = RunEpisode(OpenWorld(), EpisodeConfig{}, Constant(1.0));
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.collision);
  EXPECT_FALSE(r.timeout);
  // The goal circle is 9 m away. A 0.5 s ramp at 2 m/s^2 covers 0.25 m, then 8.75 s at 1 m/s:
  // 9.25 s after the start. The timer starts at 0.1 m, sqrt(2 * 0.1 / 2) s in.
  EXPECT_NEAR(r.time, 9.25 - std::sqrt(0.1), 0.02);
  EXPECT_DOUBLE_EQ(r.score, BarnScore(true, r.time, 5.0, 2.0));
  EXPECT_DOUBLE_EQ(r.score_4_8, BarnScore(true, r.time, 5.0, 4.0));
  EXPECT_NEAR(r.trajectory.back().y, 9.0, 0.05);
}

TEST(EpisodeTest, ContactEndsTheRunAsACollisionEvenAtSpeed) {
  // A thin cylinder (2 cm radius) on the path, approached at 2 m/s: sub-steps catch it.
  const EpisodeResult r =
      RunEpisode(OpenWorld({{{0.0, 4.0}, 0.02}}), EpisodeConfig{}, Constant(2.0));
  EXPECT_TRUE(r.collision);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.score, 0.0);
  const double front = r.trajectory.back().y + 0.21;  // the box's front edge
  EXPECT_GT(front, 4.0 - 0.02 - 1e-9);
  EXPECT_LT(front, 4.0 - 0.02 + 0.011) << "the contact is found within one sub-step";
}

TEST(EpisodeTest, FewerSubstepsWouldTunnel) {
  // The same run checked once per 0.5 s at 2 m/s jumps over the cylinder - why sub-steps exist.
  EpisodeConfig coarse;
  coarse.control_period = 0.5;
  coarse.substeps = 1;
  const EpisodeResult r = RunEpisode(OpenWorld({{{0.0, 4.05}, 0.02}}), coarse, Constant(2.0));
  EXPECT_FALSE(r.collision);
}

TEST(EpisodeTest, StandingStillTimesOutAndTheTimerNeverStarts) {
  BarnWorld w = OpenWorld();
  w.time_limit = 5.0;
  const EpisodeResult r = RunEpisode(w, EpisodeConfig{}, Constant(0.0));
  EXPECT_TRUE(r.timeout);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.time, 0.0);
  EXPECT_NEAR(r.steps * 0.05, 5.0, 0.06);
}

TEST(EpisodeTest, TheTimerStartsAtTenCentimetres) {
  // Waiting 3 s before driving does not count on the BARN timer.
  const Controller waits = [](const Observation& o) {
    return o.t < 3.0 ? robot::Twist{0.0, 0.0} : robot::Twist{1.0, 0.0};
  };
  const EpisodeResult direct = RunEpisode(OpenWorld(), EpisodeConfig{}, Constant(1.0));
  const EpisodeResult late = RunEpisode(OpenWorld(), EpisodeConfig{}, waits);
  ASSERT_TRUE(late.success);
  EXPECT_NEAR(late.time, direct.time, 0.06);
  EXPECT_NEAR(late.trajectory.back().t, direct.trajectory.back().t + 3.0, 0.06);
}

TEST(EpisodeTest, TheControllerSeesTheScanAndTheGoal) {
  int seen = 0;
  const Controller check = [&](const Observation& o) {
    EXPECT_EQ(o.ranges.size(), 720u);
    EXPECT_DOUBLE_EQ(o.goal.y, 10.0);
    // The cylinder 5 m ahead shows on the beams straight ahead.
    if (o.pose.y < 1.0) {
      EXPECT_NEAR(o.ranges[360], 5.0 - o.pose.y - 0.3, 0.02);
    }
    ++seen;
    return robot::Twist{0.5, 0.0};
  };
  BarnWorld w = OpenWorld({{{0.0, 5.0}, 0.3}});
  RunEpisode(w, EpisodeConfig{}, check);
  EXPECT_GT(seen, 10);
}

TEST(EpisodeTest, TrajectoryCsvHasTheExchangeFormat) {
  const EpisodeResult r = RunEpisode(OpenWorld(), EpisodeConfig{}, Constant(1.0));
  const testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/trajectory.csv";
  ASSERT_TRUE(WriteTrajectoryCsv(path, r.trajectory).ok());
  const std::string csv = *common::ReadFile(path);
  EXPECT_EQ(csv.substr(0, 10), "t,x,y,yaw\n");
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), r.trajectory.size() + 1);
}

}  // namespace
}  // namespace mirage::sim
