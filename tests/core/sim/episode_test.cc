#include "core/sim/episode.h"

#include <gtest/gtest.h>

#include <algorithm>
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

// Steers away from the nearer side and slows for what is ahead, so the command depends on
// every noisy range (and so on the order of the random draws).
robot::Twist Reactive(const Observation& o) {
  float left = 0.0f, right = 0.0f, ahead = 1e9f;
  const size_t n = o.ranges.size();
  for (size_t i = 0; i < n; ++i) {
    const float r = std::isfinite(o.ranges[i]) ? std::min(o.ranges[i], 5.0f) : 5.0f;
    (i < n / 2 ? right : left) += 1.0f / r;
    if (i > n * 2 / 5 && i < n * 3 / 5) ahead = std::min(ahead, r);
  }
  const double to_goal =
      std::atan2(o.goal.y - o.pose.y, o.goal.x - o.pose.x) - o.pose.yaw + 0.1 * std::sin(o.t);
  return {std::min(1.5, 0.6 * static_cast<double>(ahead)),
          1.5 * std::atan2(std::sin(to_goal), std::cos(to_goal)) +
              0.02 * static_cast<double>(right - left)};
}

void ExpectSameResult(const EpisodeResult& a, const EpisodeResult& b) {
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.collision, b.collision);
  EXPECT_EQ(a.timeout, b.timeout);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.score_4_8, b.score_4_8);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].t, b.trajectory[k].t) << k;
    EXPECT_EQ(a.trajectory[k].x, b.trajectory[k].x) << k;
    EXPECT_EQ(a.trajectory[k].y, b.trajectory[k].y) << k;
    EXPECT_EQ(a.trajectory[k].yaw, b.trajectory[k].yaw) << k;
  }
}

TEST(EpisodeTest, ObserveAndStepGiveRunEpisodesResultBitForBit) {
  BarnWorld w = OpenWorld({{{0.3, 3.0}, 0.3}, {{-0.6, 5.0}, 0.3}, {{0.5, 7.0}, 0.2}});
  EpisodeConfig config;
  config.lidar_noise_std = 0.05;  // noise large enough to change the commands
  std::vector<double> finals;
  for (uint64_t seed : {1u, 2u, 3u}) {
    config.seed = seed;
    const EpisodeResult direct = RunEpisode(w, config, Reactive);
    Episode episode(w, config);
    while (!episode.done()) {
      const Observation first = episode.Observe();
      const Observation& again = episode.Observe();  // the same step: no new draw
      EXPECT_EQ(first.ranges, again.ranges);
      EXPECT_EQ(first.t, episode.t());
      episode.Step(Reactive(again));
    }
    ExpectSameResult(direct, episode.result());
    EXPECT_GT(direct.steps, 20);
    finals.push_back(direct.trajectory.back().x);
  }
  // The noise reaches the commands: another seed is another run.
  EXPECT_NE(finals[0], finals[1]);
  EXPECT_NE(finals[1], finals[2]);
}

TEST(EpisodeTest, AStepWithoutObservingStillDrawsItsScan) {
  EpisodeConfig config;
  config.lidar_noise_std = 0.05;
  const BarnWorld w = OpenWorld({{{0.0, 4.0}, 0.3}});
  Episode watched(w, config), blind(w, config);
  for (int k = 0; k < 5; ++k) {
    watched.Observe();
    watched.Step({0.5, 0.1});
    blind.Step({0.5, 0.1});
  }
  EXPECT_EQ(watched.Observe().ranges, blind.Observe().ranges);
  EXPECT_EQ(watched.Observe().pose.x, blind.Observe().pose.x);
}

TEST(EpisodeTest, StepDoesNothingOnceDone) {
  BarnWorld w = OpenWorld();
  w.time_limit = 0.2;
  Episode episode(w, EpisodeConfig{});
  while (!episode.done()) episode.Step({0.0, 0.0});
  EXPECT_TRUE(episode.result().timeout);
  const int steps = episode.result().steps;
  const double t = episode.t();
  episode.Step({1.0, 0.0});
  EXPECT_EQ(episode.result().steps, steps);
  EXPECT_EQ(episode.t(), t);
  EXPECT_EQ(episode.pose().y, 0.0);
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
