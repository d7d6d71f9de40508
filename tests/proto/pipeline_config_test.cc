#include "proto/convert/pipeline_config.h"

#include <string>

#include <gtest/gtest.h>

namespace mirage::proto_convert {
namespace {

std::string Message(const absl::Status& s) { return std::string(s.message()); }

TEST(PipelineConfigTest, EmptyTextKeepsTheDefaults) {
  absl::StatusOr<PipelineSettings> s = ParsePipelineConfig("", "empty", PipelineSettings{});
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->hallucination.lidar.beams, 720);
  EXPECT_DOUBLE_EQ(s->hallucination.footprint.length, 0.508);
  EXPECT_DOUBLE_EQ(s->exploration.rate_hz, 50.0);
}

TEST(PipelineConfigTest, PresentFieldsReplaceDefaults) {
  const char* text = R"pb(
    robot {
      footprint { length: 0.6 padding: 0.02 }
      limits { v_max: 1.5 }
    }
    lidar { range_max: 2.0 mount_x: 0.1 }
    exploration { v_min: 0.1 v_max: 0.9 duration_s: 30 }
    hallucination {
      plan { horizon_s: 5 }
      minimal { triple_half_span_m: 0.4 }
      sampler { free_probability: 0.5 }
      scans_per_sample: 2
      flip: false
    }
  )pb";
  absl::StatusOr<PipelineSettings> s = ParsePipelineConfig(text, "test", PipelineSettings{});
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(s->hallucination.footprint.length, 0.6);
  EXPECT_DOUBLE_EQ(s->hallucination.footprint.width, 0.430);  // untouched
  EXPECT_DOUBLE_EQ(s->hallucination.footprint.padding, 0.02);
  EXPECT_DOUBLE_EQ(s->exploration.limits.v_max, 1.5);
  EXPECT_DOUBLE_EQ(s->hallucination.lidar.range_max, 2.0);
  EXPECT_DOUBLE_EQ(s->hallucination.lidar.mount.x, 0.1);
  EXPECT_DOUBLE_EQ(s->exploration.v_max, 0.9);
  EXPECT_DOUBLE_EQ(s->exploration.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(s->hallucination.plan.horizon_s, 5.0);
  EXPECT_DOUBLE_EQ(s->hallucination.minimal.triple_half_span_m, 0.4);
  EXPECT_DOUBLE_EQ(s->hallucination.sampler.free_probability, 0.5);
  EXPECT_EQ(s->hallucination.scans_per_sample, 2);
  EXPECT_FALSE(s->hallucination.flip);
}

TEST(PipelineConfigTest, UnknownKeysAreErrorsWithTheirPosition) {
  absl::StatusOr<PipelineSettings> s =
      ParsePipelineConfig("lidar {\n  beamz: 3\n}\n", "my.textproto", PipelineSettings{});
  ASSERT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(s.status()).find("my.textproto: 2:"), std::string::npos) << s.status();
  EXPECT_NE(Message(s.status()).find("beamz"), std::string::npos) << s.status();
}

TEST(PipelineConfigTest, SyntaxAndTypeErrors) {
  EXPECT_FALSE(ParsePipelineConfig("lidar { beams: ", "x", PipelineSettings{}).ok());
  EXPECT_FALSE(ParsePipelineConfig("lidar { beams: 1.5 }", "x", PipelineSettings{}).ok());
  EXPECT_FALSE(ParsePipelineConfig("lidar { beams: \"many\" }", "x", PipelineSettings{}).ok());
}

TEST(PipelineConfigTest, InvalidValuesAreRejectedWithTheReason) {
  absl::StatusOr<PipelineSettings> s =
      ParsePipelineConfig("lidar { range_max: -1 }", "cfg", PipelineSettings{});
  ASSERT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(s.status()).find("cfg: lidar ranges"), std::string::npos) << s.status();
  EXPECT_FALSE(ParsePipelineConfig("exploration { v_max: 5 }", "cfg", PipelineSettings{}).ok());
  EXPECT_FALSE(ParsePipelineConfig("lidar { range_max: nan }", "cfg", PipelineSettings{}).ok());
  EXPECT_FALSE(
      ParsePipelineConfig("hallucination { sample_stride: 0 }", "cfg", PipelineSettings{}).ok());
}

TEST(PipelineConfigTest, MissingFileIsNotFound) {
  EXPECT_EQ(
      LoadPipelineConfig("/nonexistent/pipeline.textproto", PipelineSettings{}).status().code(),
      absl::StatusCode::kNotFound);
}

TEST(PipelineConfigTest, TheShippedConfigParsesAndEqualsTheDefaults) {
  absl::StatusOr<PipelineSettings> s = LoadPipelineConfig(
      std::string(MIRAGE_SOURCE_DIR) + "/config/pipeline.textproto", PipelineSettings{});
  ASSERT_TRUE(s.ok()) << s.status();
  const PipelineSettings d;
  EXPECT_EQ(s->hallucination.Describe(), d.hallucination.Describe());
  EXPECT_DOUBLE_EQ(s->exploration.duration_s, d.exploration.duration_s);
  EXPECT_DOUBLE_EQ(s->exploration.limits.angular_accel, d.exploration.limits.angular_accel);
}

}  // namespace
}  // namespace mirage::proto_convert
