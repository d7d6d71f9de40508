#include "core/data/exploration.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "core/data/recorded_run.h"
#include "core/robot/unicycle.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace mirage::data {
namespace {

using ::testing::HasSubstr;

RecordedRun MustExplore(const ExplorationConfig& config, uint64_t seed) {
  absl::StatusOr<RecordedRun> run = Explore(config, seed);
  EXPECT_TRUE(run.ok()) << run.status();
  return run.ok() ? *std::move(run) : RecordedRun{};
}

bool SameRecords(const RecordedRun& a, const RecordedRun& b) {
  if (a.records.size() != b.records.size()) return false;
  for (size_t i = 0; i < a.records.size(); ++i) {
    const RunRecord& x = a.records[i];
    const RunRecord& y = b.records[i];
    if (x.t != y.t || x.pose.x != y.pose.x || x.pose.y != y.pose.y || x.pose.yaw != y.pose.yaw ||
        x.velocity.v != y.velocity.v || x.velocity.w != y.velocity.w ||
        x.command.v != y.command.v || x.command.w != y.command.w) {
      return false;
    }
  }
  return true;
}

TEST(ExplorationPresetTest, NamesAndValues) {
  absl::StatusOr<ExplorationConfig> d04 = ExplorationPreset("d0.4");
  ASSERT_TRUE(d04.ok());
  EXPECT_EQ(d04->dataset, "d0.4");
  EXPECT_DOUBLE_EQ(d04->v_min, 0.38);
  EXPECT_DOUBLE_EQ(d04->v_max, 0.42);
  EXPECT_DOUBLE_EQ(d04->w_max, 1.57);
  absl::StatusOr<ExplorationConfig> d10 = ExplorationPreset("d1.0");
  ASSERT_TRUE(d10.ok());
  EXPECT_EQ(d10->dataset, "d1.0");
  EXPECT_DOUBLE_EQ(d10->v_min, 0.0);
  EXPECT_DOUBLE_EQ(d10->v_max, 1.0);
  EXPECT_DOUBLE_EQ(d10->w_max, 1.57);
  EXPECT_TRUE(d04->Validate().ok());
  EXPECT_TRUE(d10->Validate().ok());
  for (const std::string name : {"x", "", "d0.5", "D0.4", "d1"}) {
    absl::StatusOr<ExplorationConfig> bad = ExplorationPreset(name);
    ASSERT_FALSE(bad.ok()) << name;
    EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(bad.status().message()), HasSubstr("'" + name + "'"));
  }
}

TEST(ExplorationTest, DefaultRunHasOneRecordPerPeriod) {
  const RecordedRun run = MustExplore(ExplorationPresetD04(), 1);
  ASSERT_EQ(run.records.size(), 30001u);  // 600 s at 50 Hz, both ends included
  EXPECT_EQ(run.dataset, "d0.4");
  EXPECT_EQ(run.seed, 1u);
  EXPECT_DOUBLE_EQ(run.rate_hz, 50.0);
  EXPECT_THAT(run.provenance, HasSubstr("d0.4"));
  EXPECT_THAT(run.provenance, HasSubstr("seed=1"));
  for (size_t k = 0; k < run.records.size(); ++k) {
    ASSERT_NEAR(run.records[k].t, static_cast<double>(k) / 50.0, 1e-9) << k;
    if (k > 0) {
      ASSERT_NEAR(run.records[k].t - run.records[k - 1].t, 0.02, 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(run.records.front().t, 0.0);
  EXPECT_NEAR(run.records.back().t, 600.0, 1e-9);
  // Starts at rest at the origin.
  const RunRecord& first = run.records.front();
  EXPECT_EQ(first.pose.x, 0.0);
  EXPECT_EQ(first.pose.y, 0.0);
  EXPECT_EQ(first.pose.yaw, 0.0);
  EXPECT_EQ(first.velocity.v, 0.0);
  EXPECT_EQ(first.velocity.w, 0.0);
}

TEST(ExplorationTest, OtherRatesAndDurations) {
  ExplorationConfig config = ExplorationPresetD10();
  config.rate_hz = 10.0;
  config.duration_s = 3.0;
  RecordedRun run = MustExplore(config, 2);
  ASSERT_EQ(run.records.size(), 31u);
  EXPECT_NEAR(run.records[5].t, 0.5, 1e-12);
  config.rate_hz = 1000.0;
  config.duration_s = 0.25;
  run = MustExplore(config, 2);
  ASSERT_EQ(run.records.size(), 251u);
}

TEST(ExplorationTest, D04KeepsSpeedNearPointFourAfterRampUp) {
  const RecordedRun run = MustExplore(ExplorationPresetD04(), 7);
  int sign_changes = 0;
  double previous_w = 0.0;
  for (const RunRecord& r : run.records) {
    ASSERT_LE(std::abs(r.command.w), 1.57 + 1e-12) << "t " << r.t;
    ASSERT_GE(r.command.v, 0.0);
    ASSERT_LE(r.command.v, 0.42 + 1e-12);
    if (r.t >= 1.0) {
      ASSERT_GE(r.command.v, 0.38 - 1e-12) << "t " << r.t;
      ASSERT_GE(r.velocity.v, 0.38 - 1e-12) << "t " << r.t;
    }
    if (r.command.w * previous_w < 0.0) ++sign_changes;
    if (r.command.w != 0.0) previous_w = r.command.w;
  }
  // The first 0.38 s are the ramp from rest at 1 m/s^2.
  EXPECT_LT(run.records[10].command.v, 0.38);
  // Targets change every 0.5 .. 2 s: w changes sign often, but at most once per target.
  EXPECT_GT(sign_changes, 50);
  EXPECT_LE(sign_changes, 1201);
}

TEST(ExplorationTest, D10CoversTheSpeedRange) {
  const RecordedRun run = MustExplore(ExplorationPresetD10(), 3);
  int slow = 0, fast = 0, turning_left = 0, turning_right = 0;
  for (const RunRecord& r : run.records) {
    ASSERT_GE(r.command.v, 0.0);
    ASSERT_LE(r.command.v, 1.0);
    ASSERT_LE(std::abs(r.command.w), 1.57 + 1e-12);
    slow += r.command.v < 0.2 ? 1 : 0;
    fast += r.command.v > 0.8 ? 1 : 0;
    turning_left += r.command.w > 1.0 ? 1 : 0;
    turning_right += r.command.w < -1.0 ? 1 : 0;
  }
  const int n = static_cast<int>(run.records.size());
  EXPECT_GT(slow, n / 50);
  EXPECT_GT(fast, n / 50);
  EXPECT_GT(turning_left, n / 50);
  EXPECT_GT(turning_right, n / 50);
}

TEST(ExplorationTest, CommandsAreSmoothAndVelocityFollowsTheCommand) {
  for (ExplorationConfig config : {ExplorationPresetD04(), ExplorationPresetD10()}) {
    const RecordedRun run = MustExplore(config, 11);
    const double dt = 1.0 / config.rate_hz;
    const double dv = config.command_linear_accel * dt + 1e-12;
    const double dw = config.command_angular_accel * dt + 1e-12;
    int distinct_w = 0;
    for (size_t k = 1; k < run.records.size(); ++k) {
      const RunRecord& prev = run.records[k - 1];
      const RunRecord& cur = run.records[k];
      ASSERT_LE(std::abs(cur.command.v - prev.command.v), dv) << "record " << k;
      ASSERT_LE(std::abs(cur.command.w - prev.command.w), dw) << "record " << k;
      distinct_w += cur.command.w != prev.command.w ? 1 : 0;
      // The robot's limits exceed the command's, so it tracks the command exactly, one period
      // late, and moves along the arc of that velocity.
      ASSERT_EQ(cur.velocity.v, prev.command.v) << "record " << k;
      ASSERT_EQ(cur.velocity.w, prev.command.w) << "record " << k;
      const geometry::Pose2 expected = robot::Integrate(prev.pose, cur.velocity, dt);
      ASSERT_NEAR(cur.pose.x, expected.x, 1e-9);
      ASSERT_NEAR(cur.pose.y, expected.y, 1e-9);
      ASSERT_NEAR(cur.pose.yaw, expected.yaw, 1e-9);
    }
    EXPECT_GT(distinct_w, static_cast<int>(run.records.size()) / 4) << config.dataset;
  }
}

TEST(ExplorationTest, SlowCommandAccelerationLimitsTheCommand) {
  ExplorationConfig config = ExplorationPresetD10();
  config.command_linear_accel = 0.1;
  config.command_angular_accel = 0.2;
  config.duration_s = 60.0;
  const RecordedRun run = MustExplore(config, 5);
  for (size_t k = 1; k < run.records.size(); ++k) {
    ASSERT_LE(std::abs(run.records[k].command.v - run.records[k - 1].command.v),
              0.1 / 50.0 + 1e-12);
    ASSERT_LE(std::abs(run.records[k].command.w - run.records[k - 1].command.w),
              0.2 / 50.0 + 1e-12);
  }
}

TEST(ExplorationTest, SeedDeterminism) {
  ExplorationConfig config = ExplorationPresetD10();
  config.duration_s = 120.0;
  const RecordedRun a = MustExplore(config, 42);
  const RecordedRun b = MustExplore(config, 42);
  const RecordedRun c = MustExplore(config, 43);
  EXPECT_TRUE(SameRecords(a, b));
  EXPECT_EQ(a.provenance, b.provenance);
  ASSERT_EQ(a.records.size(), c.records.size());
  EXPECT_FALSE(SameRecords(a, c));
  EXPECT_NE(a.provenance, c.provenance);
  // Different seeds differ early on, not just somewhere.
  EXPECT_NE(a.records[100].command.w, c.records[100].command.w);
}

TEST(ExplorationTest, RobotMoves) {
  const RecordedRun run = MustExplore(ExplorationPresetD04(), 9);
  double path = 0.0;
  for (size_t k = 1; k < run.records.size(); ++k) {
    path += (run.records[k].pose.Position() - run.records[k - 1].pose.Position()).Norm();
  }
  // About 0.4 m/s for 600 s.
  EXPECT_NEAR(path, 240.0, 5.0);
}

TEST(ExplorationConfigTest, ValidateRejectsBadConfigs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::string, std::function<void(ExplorationConfig&)>>> cases = {
      {"v_max over the robot", [](ExplorationConfig& c) { c.v_max = c.limits.v_max + 0.1; }},
      {"v_min under the robot", [](ExplorationConfig& c) { c.v_min = c.limits.v_min - 0.1; }},
      {"v_min > v_max", [](ExplorationConfig& c) { c.v_min = 0.5, c.v_max = 0.4; }},
      {"NaN v_max", [=](ExplorationConfig& c) { c.v_max = nan; }},
      {"w_max negative", [](ExplorationConfig& c) { c.w_max = -0.1; }},
      {"w_max over the robot", [](ExplorationConfig& c) { c.w_max = c.limits.w_max + 0.1; }},
      {"NaN w_max", [=](ExplorationConfig& c) { c.w_max = nan; }},
      {"hold_min zero", [](ExplorationConfig& c) { c.hold_min_s = 0.0; }},
      {"hold_max < hold_min", [](ExplorationConfig& c) { c.hold_max_s = 0.4; }},
      {"hold_max infinite", [=](ExplorationConfig& c) { c.hold_max_s = inf; }},
      {"command accel zero", [](ExplorationConfig& c) { c.command_linear_accel = 0.0; }},
      {"command accel NaN", [=](ExplorationConfig& c) { c.command_angular_accel = nan; }},
      {"rate zero", [](ExplorationConfig& c) { c.rate_hz = 0.0; }},
      {"rate NaN", [=](ExplorationConfig& c) { c.rate_hz = nan; }},
      {"rate too high", [](ExplorationConfig& c) { c.rate_hz = 5000.0; }},
      {"duration negative", [](ExplorationConfig& c) { c.duration_s = -1.0; }},
      {"duration zero", [](ExplorationConfig& c) { c.duration_s = 0.0; }},
      {"duration too long", [](ExplorationConfig& c) { c.duration_s = 1e6; }},
      {"duration NaN", [=](ExplorationConfig& c) { c.duration_s = nan; }},
      {"bad robot limits", [](ExplorationConfig& c) { c.limits.linear_accel = -1.0; }},
  };
  for (const auto& [what, mutate] : cases) {
    ExplorationConfig config = ExplorationPresetD04();
    mutate(config);
    const absl::Status s = config.Validate();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << what << ": " << s;
    absl::StatusOr<RecordedRun> run = Explore(config, 1);
    EXPECT_EQ(run.status().code(), absl::StatusCode::kInvalidArgument) << what;
  }
  ExplorationConfig zero_w = ExplorationPresetD04();
  zero_w.w_max = 0.0;  // straight driving is allowed
  EXPECT_TRUE(zero_w.Validate().ok());
}

}  // namespace
}  // namespace mirage::data
