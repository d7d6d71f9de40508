#include "core/eval/trajectory_replay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/common/atomic_file.h"
#include "core/sim/episode.h"
#include "tests/support/barn_dir.h"
#include "tests/support/temp_dir.h"

namespace mirage::eval {
namespace {

using ::testing::HasSubstr;

// An open world: start at the origin facing +y, goal 10 m ahead, optional cylinders.
sim::BarnWorld OpenWorld(std::vector<geometry::Circle> obstacles = {}) {
  sim::BarnWorld w;
  w.start = {0.0, 0.0, M_PI / 2};
  w.goal = {0.0, 10.0};
  w.goal_tolerance = 1.0;
  w.time_limit = 100.0;
  w.optimal_time_official = 5.0;
  w.obstacles = std::move(obstacles);
  return w;
}

sim::Controller Constant(double v, double w = 0.0) {
  return [v, w](const sim::Observation&) { return robot::Twist{v, w}; };
}

// Simulates, writes the trajectory in the exchange format, reads it back and replays it.
struct RoundTrip {
  sim::EpisodeResult simulated;
  ReplayResult replayed;
};
RoundTrip SimulateAndReplay(const sim::BarnWorld& world, const sim::Controller& controller) {
  RoundTrip r;
  r.simulated = sim::RunEpisode(world, sim::EpisodeConfig{}, controller);
  mirage::testing::ScopedTestDir dir;
  const std::string path = dir.path() + "/run.csv";
  EXPECT_TRUE(sim::WriteTrajectoryCsv(path, r.simulated.trajectory).ok());
  absl::StatusOr<std::vector<sim::TrajectoryPoint>> points = ReadTrajectoryCsv(path);
  EXPECT_TRUE(points.ok()) << points.status();
  if (points.ok()) r.replayed = ReplayTrajectory(world, *points, ReplayConfig{});
  return r;
}

void ExpectAgree(const RoundTrip& r) {
  EXPECT_EQ(r.replayed.success, r.simulated.success);
  EXPECT_EQ(r.replayed.collision, r.simulated.collision);
  EXPECT_EQ(r.replayed.timeout, r.simulated.timeout);
  EXPECT_FALSE(r.replayed.incomplete);
  // The file holds t to 0.1 ms.
  EXPECT_NEAR(r.replayed.time, r.simulated.time, 2e-4);
  EXPECT_NEAR(r.replayed.score, r.simulated.score, 1e-4);
  EXPECT_NEAR(r.replayed.score_4_8, r.simulated.score_4_8, 1e-4);
  EXPECT_EQ(r.replayed.rows_after_end, 0u) << "the simulator stops at the event";
  EXPECT_EQ(r.replayed.end_row + 1, r.simulated.trajectory.size());
}

TEST(TrajectoryReplayTest, ASuccessfulRunReplaysAsTheSame) {
  const RoundTrip r = SimulateAndReplay(OpenWorld(), Constant(1.0));
  ASSERT_TRUE(r.simulated.success);
  ExpectAgree(r);
}

TEST(TrajectoryReplayTest, ACollisionReplaysAsTheSame) {
  const RoundTrip r = SimulateAndReplay(OpenWorld({{{0.0, 4.0}, 0.075}}), Constant(1.5));
  ASSERT_TRUE(r.simulated.collision);
  ExpectAgree(r);
}

TEST(TrajectoryReplayTest, ATimeoutReplaysAsTheSame) {
  sim::BarnWorld world = OpenWorld();
  world.time_limit = 4.0;
  // Circles slowly: the timer starts, the goal is never reached.
  const RoundTrip r = SimulateAndReplay(world, Constant(0.3, 0.6));
  ASSERT_TRUE(r.simulated.timeout);
  ExpectAgree(r);
}

TEST(TrajectoryReplayTest, BarnWorldsReplayAsSimulated) {
  // Straight runs and gentle curves through real BARN fields: collisions and successes.
  int collisions = 0, successes = 0;
  for (int index : {1, 2, 50, 101, 299}) {
    char name[32];
    std::snprintf(name, sizeof(name), "/worlds/world_%03d.txt", index);
    absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(
        mirage::testing::BarnDir() + name, mirage::testing::BarnDir() + "/containment_walls.txt");
    ASSERT_TRUE(world.ok()) << world.status();
    for (double w : {0.0, 0.05, -0.08}) {
      const RoundTrip r = SimulateAndReplay(*world, Constant(1.0, w));
      SCOPED_TRACE(::testing::Message() << "world " << index << ", w " << w);
      ExpectAgree(r);
      collisions += r.simulated.collision ? 1 : 0;
      successes += r.simulated.success ? 1 : 0;
    }
  }
  EXPECT_GT(collisions, 0);
}

TEST(TrajectoryReplayTest, AContactAnywhereInTheFileIsACollision) {
  // A hand-written trajectory passing through a cylinder, then reaching the goal.
  const sim::BarnWorld world = OpenWorld({{{0.0, 5.0}, 0.075}});
  std::vector<sim::TrajectoryPoint> points;
  for (int k = 0; k <= 100; ++k) points.push_back({0.1 * k, 0.0, 0.1 * k, M_PI / 2});
  const ReplayResult r = ReplayTrajectory(world, points, ReplayConfig{});
  EXPECT_TRUE(r.collision);
  EXPECT_FALSE(r.success);
  // The box's front (0.21 m ahead) reaches the cylinder (0.075 m) at y = 4.715: row 48.
  EXPECT_EQ(r.end_row, 48u);
  EXPECT_EQ(r.rows_after_end, 52u);
  EXPECT_NEAR(r.time, 4.8 - 0.1, 1e-9) << "the timer started at row 1 (0.1 m)";
}

TEST(TrajectoryReplayTest, AnEndPastTheTimeLimitIsATimeout) {
  sim::BarnWorld world = OpenWorld();
  world.time_limit = 5.0;
  std::vector<sim::TrajectoryPoint> points;
  for (int k = 0; k <= 100; ++k) points.push_back({0.1 * k, 0.0, 0.1 * k, M_PI / 2});
  const ReplayResult r = ReplayTrajectory(world, points, ReplayConfig{});
  EXPECT_TRUE(r.timeout);
  EXPECT_FALSE(r.success);
}

TEST(TrajectoryReplayTest, AShortTrajectoryIsIncomplete) {
  std::vector<sim::TrajectoryPoint> points = {{0.0, 0.0, 0.0, M_PI / 2}, {1.0, 0.0, 1.0, M_PI / 2}};
  const ReplayResult r = ReplayTrajectory(OpenWorld(), points, ReplayConfig{});
  EXPECT_TRUE(r.incomplete);
  EXPECT_FALSE(r.success || r.collision || r.timeout);
  EXPECT_NEAR(r.time, 0.0, 1e-12) << "the timer started on the last row";
}

TEST(TrajectoryCsvTest, ParsesTheExchangeFormat) {
  absl::StatusOr<std::vector<sim::TrajectoryPoint>> p =
      ParseTrajectoryCsv("t,x,y,yaw\r\n0,1,2,3\r\n0.5,-1.5,2e-1,-0.25\r\n", "a.csv");
  ASSERT_TRUE(p.ok()) << p.status();
  ASSERT_EQ(p->size(), 2u);
  EXPECT_EQ((*p)[1].t, 0.5);
  EXPECT_EQ((*p)[1].x, -1.5);
  EXPECT_EQ((*p)[1].y, 0.2);
  EXPECT_EQ((*p)[1].yaw, -0.25);
  // Without a final newline too.
  EXPECT_TRUE(ParseTrajectoryCsv("t,x,y,yaw\n0,1,2,3", "a.csv").ok());
}

TEST(TrajectoryCsvTest, RejectsBadFilesNamingTheLine) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"", "run.csv: empty trajectory"},
      {"t,x,y\n0,0,0\n", "run.csv:1: expected the header 't,x,y,yaw'"},
      {"t,x,y,yaw\n", "run.csv: no trajectory rows"},
      {"t,x,y,yaw\n0,0,0,0\n0.1,0,0\n", "run.csv:3: expected 4 fields (t,x,y,yaw), got 3"},
      {"t,x,y,yaw\n0,0,0,0\n0.1,0,0,0,0\n", "run.csv:3: expected 4 fields (t,x,y,yaw), got 5"},
      {"t,x,y,yaw\n0,0,0,0\n\n0.2,0,0,0\n", "run.csv:3: expected 4 fields (t,x,y,yaw), got 0"},
      {"t,x,y,yaw\n0,0,abc,0\n", "run.csv:2: y 'abc' is not a finite number"},
      {"t,x,y,yaw\n0,0,0,nan\n", "run.csv:2: yaw 'nan' is not a finite number"},
      {"t,x,y,yaw\n0,0, 1,0\n", "run.csv:2: y ' 1' is not a finite number"},
      {"t,x,y,yaw\n-1,0,0,0\n", "run.csv:2: t must not be negative"},
      {"t,x,y,yaw\n0,0,0,0\n0.1,0,0,0\n0.1,0,0,0\n", "run.csv:4: t 0.1 does not increase"},
  };
  for (const Case& c : cases) {
    absl::StatusOr<std::vector<sim::TrajectoryPoint>> p = ParseTrajectoryCsv(c.text, "run.csv");
    ASSERT_FALSE(p.ok()) << c.text;
    EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(p.status().message()), HasSubstr(c.message)) << c.text;
  }
}

TEST(TrajectoryCsvTest, AMissingFileIsNamed) {
  absl::StatusOr<std::vector<sim::TrajectoryPoint>> p = ReadTrajectoryCsv("/nonexistent/t.csv");
  ASSERT_FALSE(p.ok());
  EXPECT_THAT(std::string(p.status().message()), HasSubstr("/nonexistent/t.csv"));
}

}  // namespace
}  // namespace mirage::eval
