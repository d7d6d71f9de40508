#include "core/hallucination/sample_builder.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/data/exploration.h"
#include "core/data/sample_file.h"
#include "tests/support/test_plans.h"

namespace mirage::hallucination {
namespace {

data::RecordedRun ShortExploration(const std::string& dataset, double seconds) {
  data::ExplorationConfig c = *data::ExplorationPreset(dataset);
  c.duration_s = seconds;
  return *data::Explore(c, 42);
}

TEST(SampleBuilderTest, MostConstrainedCountsAndFlips) {
  const data::RecordedRun run = ShortExploration("d0.4", 30.0);
  HallucinationConfig config;
  absl::StatusOr<data::SampleSet> set = BuildSamples(run, config, 1, 2);
  ASSERT_TRUE(set.ok()) << set.status();
  ASSERT_EQ(set->size() % 2, 0u);
  // Samples at every 2nd record that has a full horizon ahead, each with its mirror.
  size_t with_plan = 0;
  for (size_t i = 0; i < run.records.size(); i += 2) {
    with_plan += ExtractPlan(run, i, config.plan).has_value();
  }
  EXPECT_EQ(set->size(), 2 * with_plan);
  const int beams = set->lidar.beams;
  for (size_t i = 0; i + 1 < set->size(); i += 2) {
    ASSERT_EQ(set->flipped[i], 0);
    ASSERT_EQ(set->flipped[i + 1], 1);
    ASSERT_EQ(set->source[i], set->source[i + 1]);
    ASSERT_EQ(set->source[i] % 2, 0u);
    for (int b = 0; b < beams; ++b) ASSERT_EQ(set->Scan(i)[b], set->Scan(i + 1)[beams - 1 - b]);
    EXPECT_EQ(set->goal[2 * i], set->goal[2 * i + 2]);
    EXPECT_EQ(set->goal[2 * i + 1], -set->goal[2 * i + 3]);
    EXPECT_EQ(set->action[2 * i + 1], -set->action[2 * i + 3]);
    EXPECT_EQ(set->velocity[2 * i + 1], -set->velocity[2 * i + 3]);
    EXPECT_NEAR(std::hypot(set->goal[2 * i], set->goal[2 * i + 1]), 1.0, 1e-5);
    // The label is the command recorded at the source record.
    EXPECT_FLOAT_EQ(set->action[2 * i], static_cast<float>(run.records[set->source[i]].command.v));
  }
  EXPECT_TRUE(data::ValidateSampleSet(*set).ok());
}

TEST(SampleBuilderTest, FlippedLfhScanIsTheScanOfTheMirroredPlan) {
  // The mirror of a left turn is a right turn: hallucinating it directly gives the flipped scan.
  HallucinationConfig config;
  config.flip = true;
  const data::RecordedRun left = testing::DriveRun({{{0.4, 0.6}, 12.0}});
  const data::RecordedRun right = testing::DriveRun({{{0.4, -0.6}, 12.0}});
  const data::SampleSet l = *BuildSamples(left, config, 1, 1);
  const data::SampleSet r = *BuildSamples(right, config, 1, 1);
  ASSERT_EQ(l.size(), r.size());
  for (int b = 0; b < l.lidar.beams; ++b) {
    EXPECT_NEAR(l.Scan(1)[b], r.Scan(0)[b], 1e-5) << "beam " << b;
  }
}

TEST(SampleBuilderTest, MinimalDrawsSeveralScansPerSample) {
  const data::RecordedRun run = ShortExploration("d1.0", 20.0);
  HallucinationConfig config;
  config.technique = data::Technique::kMinimal;
  config.scans_per_sample = 3;
  config.flip = false;
  const data::SampleSet set = *BuildSamples(run, config, 5, 2);
  ASSERT_EQ(set.size() % 3, 0u);
  int differing = 0;
  for (size_t i = 0; i + 2 < set.size(); i += 3) {
    ASSERT_EQ(set.source[i], set.source[i + 2]);
    for (int b = 0; b < set.lidar.beams; ++b) differing += set.Scan(i)[b] != set.Scan(i + 1)[b];
  }
  EXPECT_GT(differing, 1000) << "augmented scans of one sample should differ";
}

TEST(SampleBuilderTest, RepeatableForASeedWhateverTheThreadCount) {
  const data::RecordedRun run = ShortExploration("d1.0", 20.0);
  HallucinationConfig config;
  config.technique = data::Technique::kMinimal;
  const data::SampleSet one = *BuildSamples(run, config, 7, 1);
  const data::SampleSet two = *BuildSamples(run, config, 7, 2);
  const data::SampleSet other_seed = *BuildSamples(run, config, 8, 2);
  EXPECT_EQ(one.ranges, two.ranges);
  EXPECT_EQ(one.action, two.action);
  EXPECT_EQ(one.source, two.source);
  EXPECT_NE(one.ranges, other_seed.ranges);
}

TEST(SampleBuilderTest, ProgressReachesTheTotal) {
  const data::RecordedRun run = ShortExploration("d0.4", 15.0);
  size_t last_done = 0, last_total = 0;
  ASSERT_TRUE(BuildSamples(run, HallucinationConfig{}, 1, 2, [&](size_t done, size_t total) {
                EXPECT_GE(done, last_done);
                last_done = done;
                last_total = total;
              }).ok());
  EXPECT_EQ(last_done, last_total);
  EXPECT_EQ(last_total, (run.records.size() + 1) / 2);
}

TEST(SampleBuilderTest, RejectsRunsShorterThanAHorizonAndBadConfigs) {
  const data::RecordedRun run = ShortExploration("d0.4", 3.0);
  absl::StatusOr<data::SampleSet> set = BuildSamples(run, HallucinationConfig{}, 1, 1);
  EXPECT_EQ(set.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(set.status().message()).find("shorter than one plan horizon"),
            std::string::npos);

  const data::RecordedRun longer = ShortExploration("d0.4", 20.0);
  HallucinationConfig bad;
  bad.lidar.mount = {1.0, 0.0, 0.0};  // outside the footprint
  EXPECT_EQ(BuildSamples(longer, bad, 1, 1).status().code(), absl::StatusCode::kInvalidArgument);
  HallucinationConfig asymmetric;
  asymmetric.lidar.mount = {0.0, 0.05, 0.0};
  EXPECT_FALSE(BuildSamples(longer, asymmetric, 1, 1).ok());
  asymmetric.flip = false;
  EXPECT_TRUE(BuildSamples(longer, asymmetric, 1, 1).ok());
}

}  // namespace
}  // namespace mirage::hallucination
