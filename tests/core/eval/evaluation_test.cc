#include "core/eval/evaluation.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/eval/trajectory_replay.h"
#include "core/planning/dwa_planner.h"
#include "tests/support/barn_dir.h"
#include "tests/support/temp_dir.h"

namespace mirage::eval {
namespace {

std::vector<sim::BarnWorld> LoadWorlds(const std::vector<int>& indices) {
  std::vector<sim::BarnWorld> worlds;
  for (int index : indices) {
    absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(
        mirage::testing::BarnDir() + absl::StrFormat("/worlds/world_%03d.txt", index),
        mirage::testing::BarnDir() + "/containment_walls.txt");
    EXPECT_TRUE(world.ok()) << world.status();
    if (world.ok()) worlds.push_back(std::move(*world));
  }
  return worlds;
}

RunRecord Record(bool success, bool collision, double time, double score, double score_4_8,
                 double p50, double p99, int errors = 0) {
  RunRecord r;
  r.result.success = success;
  r.result.collision = collision;
  r.result.timeout = !success && !collision;
  r.result.time = time;
  r.result.score = score;
  r.result.score_4_8 = score_4_8;
  r.compute_us_p50 = p50;
  r.compute_us_p99 = p99;
  r.plan_errors = errors;
  r.path_length = 10.0;
  return r;
}

TEST(SummarizeTest, RatesMeansAndComputeTimes) {
  const std::vector<RunRecord> runs = {
      Record(true, false, 10.0, 0.4, 0.2, 100.0, 300.0),
      Record(true, false, 20.0, 0.3, 0.1, 200.0, 900.0, 2),
      Record(false, true, 5.0, 0.0, 0.0, 50.0, 100.0),
      Record(false, false, 100.0, 0.0, 0.0, 400.0, 500.0, 1),
  };
  const Summary s = Summarize(runs);
  EXPECT_EQ(s.runs, 4);
  EXPECT_EQ(s.successes, 2);
  EXPECT_EQ(s.collisions, 1);
  EXPECT_EQ(s.timeouts, 1);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.collision_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.timeout_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.mean_time, 15.0) << "over successes only";
  EXPECT_DOUBLE_EQ(s.mean_score, 0.7 / 4) << "failures score 0";
  EXPECT_DOUBLE_EQ(s.mean_score_4_8, 0.3 / 4);
  EXPECT_DOUBLE_EQ(s.mean_path_length, 10.0);
  EXPECT_DOUBLE_EQ(s.compute_us_p50, 150.0) << "median of 50, 100, 200, 400";
  EXPECT_DOUBLE_EQ(s.compute_us_p99, 900.0);
  EXPECT_EQ(s.plan_errors, 3);
  EXPECT_EQ(s.runs_with_plan_errors, 2);

  const Summary odd = Summarize({runs[0], runs[1], runs[2]});
  EXPECT_DOUBLE_EQ(odd.compute_us_p50, 100.0);
  EXPECT_DOUBLE_EQ(odd.mean_time, 15.0);
}

TEST(SummarizeTest, NoRunsAndNoSuccesses) {
  const Summary none = Summarize({});
  EXPECT_EQ(none.runs, 0);
  EXPECT_EQ(none.success_rate, 0.0);
  EXPECT_EQ(none.mean_time, 0.0);
  const Summary failed = Summarize({Record(false, true, 3.0, 0.0, 0.0, 1.0, 2.0)});
  EXPECT_EQ(failed.mean_time, 0.0);
  EXPECT_EQ(failed.collision_rate, 1.0);
}

void ExpectSameRun(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.world, b.world);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.result.success, b.result.success);
  EXPECT_EQ(a.result.collision, b.result.collision);
  EXPECT_EQ(a.result.timeout, b.result.timeout);
  EXPECT_EQ(a.result.time, b.result.time);
  EXPECT_EQ(a.result.score, b.result.score);
  EXPECT_EQ(a.result.steps, b.result.steps);
  EXPECT_EQ(a.path_length, b.path_length);
  EXPECT_EQ(a.cycles, b.cycles);
  EXPECT_EQ(a.plan_errors, b.plan_errors);
  for (int m = 0; m < kModeCount; ++m) EXPECT_EQ(a.mode_counts[m], b.mode_counts[m]);
  ASSERT_EQ(a.result.trajectory.size(), b.result.trajectory.size());
  for (size_t k = 0; k < a.result.trajectory.size(); ++k) {
    ASSERT_EQ(a.result.trajectory[k].x, b.result.trajectory[k].x) << k;
    ASSERT_EQ(a.result.trajectory[k].y, b.result.trajectory[k].y) << k;
    ASSERT_EQ(a.result.trajectory[k].yaw, b.result.trajectory[k].yaw) << k;
  }
}

class EvaluateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    worlds_ = new std::vector<sim::BarnWorld>(LoadWorlds({1, 2, 50}));
    dwa_ = new planning::DwaPlanner(planning::DwaConfig{}, geometry::LidarSpec::Ust10lx(30.0));
    one_thread_ =
        new std::vector<RunRecord>(Evaluate(*worlds_, *dwa_, ClosedLoopConfig{}, 5, 2, 1, nullptr));
  }
  static void TearDownTestSuite() {
    delete one_thread_;
    delete dwa_;
    delete worlds_;
  }
  static std::vector<sim::BarnWorld>* worlds_;
  static planning::DwaPlanner* dwa_;
  static std::vector<RunRecord>* one_thread_;
};
std::vector<sim::BarnWorld>* EvaluateTest::worlds_ = nullptr;
planning::DwaPlanner* EvaluateTest::dwa_ = nullptr;
std::vector<RunRecord>* EvaluateTest::one_thread_ = nullptr;

TEST_F(EvaluateTest, RecordsComeInWorldThenSeedOrder) {
  ASSERT_EQ(worlds_->size(), 3u);
  ASSERT_EQ(one_thread_->size(), 6u);
  const int expected_worlds[] = {1, 1, 2, 2, 50, 50};
  for (size_t k = 0; k < one_thread_->size(); ++k) {
    EXPECT_EQ((*one_thread_)[k].world, expected_worlds[k]) << k;
    EXPECT_EQ((*one_thread_)[k].seed, 5u + k % 2) << k;
    EXPECT_GT((*one_thread_)[k].cycles, 0);
  }
}

TEST_F(EvaluateTest, ResultsRepeatExactlyOnAnyThreadCount) {
  for (int threads : {2, 3, 16}) {
    SCOPED_TRACE(threads);
    const std::vector<RunRecord> runs =
        Evaluate(*worlds_, *dwa_, ClosedLoopConfig{}, 5, 2, threads, nullptr);
    ASSERT_EQ(runs.size(), one_thread_->size());
    for (size_t k = 0; k < runs.size(); ++k) ExpectSameRun(runs[k], (*one_thread_)[k]);
  }
}

TEST_F(EvaluateTest, ProgressIsReportedOncePerRun) {
  std::vector<int> done;
  int total_seen = 0;
  const std::vector<RunRecord> runs =
      Evaluate({(*worlds_)[0], (*worlds_)[1]}, *dwa_, ClosedLoopConfig{}, 1, 2, 2,
               [&](int d, int total, const RunRecord& last) {
                 done.push_back(d);
                 total_seen = total;
                 EXPECT_GT(last.cycles, 0);
               });
  EXPECT_EQ(total_seen, 4);
  EXPECT_EQ(done, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(runs.size(), 4u);
}

TEST_F(EvaluateTest, ReplayingTheWrittenTrajectoriesGivesTheSameOutcome) {
  mirage::testing::ScopedTestDir dir;
  for (size_t k = 0; k < one_thread_->size(); ++k) {
    const RunRecord& r = (*one_thread_)[k];
    SCOPED_TRACE(::testing::Message() << "world " << r.world << " seed " << r.seed);
    const std::string path = dir.path() + "/t.csv";
    ASSERT_TRUE(sim::WriteTrajectoryCsv(path, r.result.trajectory).ok());
    absl::StatusOr<std::vector<sim::TrajectoryPoint>> points = ReadTrajectoryCsv(path);
    ASSERT_TRUE(points.ok()) << points.status();
    const ReplayResult replay = ReplayTrajectory((*worlds_)[k / 2], *points, ReplayConfig{});
    EXPECT_EQ(replay.success, r.result.success);
    EXPECT_EQ(replay.collision, r.result.collision);
    EXPECT_EQ(replay.timeout, r.result.timeout);
    EXPECT_NEAR(replay.time, r.result.time, 2e-4);
  }
}

TEST(EvaluateEdgeTest, NoWorldsOrNoSeedsGiveNoRecords) {
  const planning::DwaPlanner dwa(planning::DwaConfig{}, geometry::LidarSpec::Ust10lx(30.0));
  EXPECT_TRUE(Evaluate({}, dwa, ClosedLoopConfig{}, 1, 3, 4, nullptr).empty());
  EXPECT_TRUE(Evaluate(LoadWorlds({1}), dwa, ClosedLoopConfig{}, 1, 0, 4, nullptr).empty());
}

}  // namespace
}  // namespace mirage::eval
