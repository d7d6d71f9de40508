#include "core/hallucination/trajectory_hallucination.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/hallucination/sample_builder.h"
#include "tests/support/test_plans.h"

namespace mirage::hallucination {
namespace {

std::vector<robot::Twist> Commands(const std::vector<testing::DriveSegment>& segments, double dt) {
  std::vector<robot::Twist> out;
  for (const testing::DriveSegment& s : segments) {
    const int steps = static_cast<int>(std::lround(s.duration / dt));
    for (int k = 0; k < steps; ++k) out.push_back(s.twist);
  }
  return out;
}

const std::vector<testing::DriveSegment> kSCurve = {
    {{0.5, 0.8}, 3.0}, {{0.6, -0.9}, 4.0}, {{-0.2, 0.3}, 1.0}, {{0.4, 0.0}, 6.0}};

TEST(TrajectoryHallucinationTest, CommandsIntegrateLikeTheUnicycle) {
  const double dt = 0.05;
  const data::RecordedRun run = RunFromCommands(Commands(kSCurve, dt), dt);
  const std::vector<geometry::Pose2> poses = testing::DrivePoses(kSCurve, dt);
  ASSERT_EQ(run.records.size(), poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_NEAR(run.records[k].pose.x, poses[k].x, 1e-9) << k;
    EXPECT_NEAR(run.records[k].pose.y, poses[k].y, 1e-9) << k;
    EXPECT_DOUBLE_EQ(run.records[k].t, static_cast<double>(k) * dt);
  }
  EXPECT_DOUBLE_EQ(run.records.front().command.w, 0.8);
  EXPECT_DOUBLE_EQ(run.records.back().velocity.v, 0.4);
}

TEST(TrajectoryHallucinationTest, VelocitiesFromPosesInvertTheIntegration) {
  const double dt = 0.04;
  const data::RecordedRun driven = RunFromCommands(Commands(kSCurve, dt), dt);
  std::vector<geometry::Pose2> poses;
  for (const data::RunRecord& r : driven.records) poses.push_back(r.pose);
  const data::RecordedRun run = RunFromPoses(poses, {}, dt);
  ASSERT_EQ(run.records.size(), poses.size());
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    ASSERT_NEAR(run.records[k].velocity.v, driven.records[k].command.v, 1e-9) << k;
    ASSERT_NEAR(run.records[k].velocity.w, driven.records[k].command.w, 1e-9) << k;
    ASSERT_EQ(run.records[k].command.v, run.records[k].velocity.v);
  }
  // Given velocities are taken as they are.
  std::vector<robot::Twist> given(poses.size(), robot::Twist{0.3, -0.1});
  EXPECT_EQ(RunFromPoses(poses, given, dt).records[7].velocity.w, -0.1);
}

TEST(TrajectoryHallucinationTest, SelectsConfigurationsWithAFullHorizon) {
  const double dt = 0.05;
  const data::RecordedRun run = RunFromCommands(Commands(kSCurve, dt), dt);
  const PlanConfig plan;
  size_t with_plan = 0;
  for (size_t i = 0; i < run.records.size(); ++i) {
    with_plan += ExtractPlan(run, i, plan).has_value();
  }
  ASSERT_GT(with_plan, 20u);
  absl::StatusOr<std::vector<size_t>> all = SelectConfigurations(run, plan, 100000);
  ASSERT_TRUE(all.ok()) << all.status();
  ASSERT_EQ(all->size(), with_plan);
  for (size_t i = 0; i < all->size(); ++i) EXPECT_EQ((*all)[i], i);

  const std::vector<size_t> five = *SelectConfigurations(run, plan, 5);
  ASSERT_EQ(five.size(), 5u);
  EXPECT_EQ(five.front(), 0u);
  EXPECT_EQ(five.back(), with_plan - 1);
  for (size_t i = 1; i < five.size(); ++i) EXPECT_GT(five[i], five[i - 1]);
  EXPECT_EQ(*SelectConfigurations(run, plan, 1), std::vector<size_t>{0});
}

TEST(TrajectoryHallucinationTest, TooShortNamesTheTrajectory) {
  const data::RecordedRun run = RunFromCommands({{0.4, 0.0}, {0.4, 0.0}}, 0.1);
  absl::StatusOr<std::vector<size_t>> s = SelectConfigurations(run, PlanConfig{}, 10);
  ASSERT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.status().message().find("trajectory"), std::string::npos) << s.status();
  EXPECT_NE(s.status().message().find("horizon"), std::string::npos) << s.status();
  data::RecordedRun empty;
  EXPECT_FALSE(SelectConfigurations(empty, PlanConfig{}, 10).ok());
}

// The trajectory path gives, record for record, what the offline sample builder gives.
TEST(TrajectoryHallucinationTest, EqualsTheOfflineSampleBuilder) {
  const double dt = 0.04;
  const data::RecordedRun run = RunFromCommands(Commands(kSCurve, dt), dt);
  for (data::Technique technique : {data::Technique::kMostConstrained, data::Technique::kMinimal}) {
    HallucinationConfig config;
    config.technique = technique;
    config.flip = false;
    config.sample_stride = 1;
    config.scans_per_sample = 3;
    const int samples = technique == data::Technique::kMinimal ? 3 : 0;
    const data::SampleSet offline = *BuildSamples(run, config, 77, 1);
    const std::vector<size_t> indices = *SelectConfigurations(run, config.plan, 9);
    const size_t per_record = technique == data::Technique::kMinimal ? 3 : 1;
    const size_t beams = static_cast<size_t>(config.lidar.beams);
    size_t visited = 0;
    absl::Status s = HallucinateConfigurations(
        run, indices, config, samples, 77, [&](const ConfigurationHallucination& c) {
          EXPECT_EQ(c.index, indices[visited]);
          ++visited;
          const size_t first = c.index * per_record;  // stride 1: sample rows follow records
          EXPECT_EQ(offline.source[first], c.index);
          EXPECT_FLOAT_EQ(offline.goal[2 * first], static_cast<float>(c.local_goal.x));
          if (technique == data::Technique::kMostConstrained) {
            EXPECT_EQ(std::vector<float>(offline.Scan(first), offline.Scan(first) + beams),
                      c.scan.exits.exit);
            EXPECT_TRUE(c.samples.empty());
            return absl::OkStatus();
          }
          EXPECT_EQ(c.scan.max_range.size(), beams);
          EXPECT_EQ(c.samples.size(), 3 * beams);
          for (size_t j = 0; j < 3; ++j) {
            EXPECT_EQ(std::vector<float>(offline.Scan(first + j), offline.Scan(first + j) + beams),
                      std::vector<float>(c.samples.begin() + j * beams,
                                         c.samples.begin() + (j + 1) * beams));
          }
          for (size_t b = 0; b < beams; ++b) {
            EXPECT_LE(c.scan.exits.exit[b], c.scan.max_range[b]);
            for (size_t j = 0; j < 3; ++j) {
              EXPECT_GE(c.samples[j * beams + b], c.scan.exits.exit[b]);
              EXPECT_LE(c.samples[j * beams + b], c.scan.max_range[b]);
            }
          }
          return absl::OkStatus();
        });
    ASSERT_TRUE(s.ok()) << s;
    EXPECT_EQ(visited, indices.size());
  }
}

TEST(TrajectoryHallucinationTest, AVisitorErrorStopsTheWalk) {
  const double dt = 0.05;
  const data::RecordedRun run = RunFromCommands(Commands(kSCurve, dt), dt);
  HallucinationConfig config;
  const std::vector<size_t> indices = *SelectConfigurations(run, config.plan, 10);
  int calls = 0;
  const absl::Status s =
      HallucinateConfigurations(run, indices, config, 0, 1, [&](const ConfigurationHallucination&) {
        ++calls;
        return absl::CancelledError("gone");
      });
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace mirage::hallucination
