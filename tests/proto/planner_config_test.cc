#include "proto/convert/planner_config.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/proto/config_fields.h"

namespace mirage::proto_convert {
namespace {

using navigation::NavigatorConfig;
using planning::DwaNormalization;
using planning::PlannerConfig;
using testing::ExpectEqual;
using testing::ExpectInvalid;
using testing::Message;
using testing::PerturbedPlanner;
using testing::SourcePath;

// --- The shipped files. ---

TEST(PlannerConfigTest, TheShippedFileEqualsTheDefaults) {
  absl::StatusOr<PlannerConfig> c =
      LoadPlannerConfig(SourcePath("config/planner.textproto"), PlannerConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, PlannerConfig{});
}

TEST(PlannerConfigTest, TheShippedFileListsEveryField) {
  // Over defaults that differ in every field, only a file that sets them all gives the defaults.
  absl::StatusOr<PlannerConfig> c =
      LoadPlannerConfig(SourcePath("config/planner.textproto"), PerturbedPlanner());
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, PlannerConfig{});
}

// --- Parsing over defaults. ---

TEST(PlannerConfigTest, EmptyTextAndEmptyPathKeepTheDefaults) {
  absl::StatusOr<PlannerConfig> c = ParsePlannerConfig("", "empty", PlannerConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, PlannerConfig{});
  c = LoadPlannerConfig("", PlannerConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, PlannerConfig{});
  absl::StatusOr<NavigatorConfig> n = LoadNavigationConfig("", NavigatorConfig{});
  ASSERT_TRUE(n.ok()) << n.status();
  ExpectEqual(*n, NavigatorConfig{});
}

TEST(PlannerConfigTest, InvalidDefaultsAreRejectedToo) {
  PlannerConfig bad;
  bad.lfh.smoothing_window = 4;
  absl::StatusOr<PlannerConfig> c = LoadPlannerConfig("", bad);
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(c.status()).find("built-in defaults: "), std::string::npos) << c.status();
}

TEST(PlannerConfigTest, APartialFileChangesOnlyItsFields) {
  const char* text = R"pb(
    lfh {
      plan_locally: false
      local_grid { size_cells: 200 }
      local_planner { robot_radius: 0.3 inflation_radius: 0.6 }
      smoothing_window: 0
      hallucination {
        plan { horizon_length_m: 1.5 }
        footprint { length: 0.6 }
      }
      turn_enter: 1.2
      check {
        rollouts: 32
        footprint { padding: 0.05 }
      }
      recovery { backup_cycles: 0 }
    }
    hlsd {
      safety: true
      max_speed: 1.25
      recovery { turn_speed: 0.5 }
    }
    dwa {
      limits { v_max: 1.0 }
      max_speed: 0.8
      min_speed: -0.1
      v_samples: 7
      footprint { width: 0.5 }
      normalization: NORMALIZATION_SUM
      link_distance: 0
    }
  )pb";
  absl::StatusOr<PlannerConfig> c = ParsePlannerConfig(text, "partial", PlannerConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  PlannerConfig want;
  want.lfh.plan_locally = false;
  want.lfh.local_grid.size_cells = 200;
  want.lfh.local_planner.robot_radius = 0.3;
  want.lfh.local_planner.inflation_radius = 0.6;
  want.lfh.smoothing_window = 0;
  want.lfh.hallucination.plan.horizon_length_m = 1.5;
  want.lfh.hallucination.footprint.length = 0.6;
  want.lfh.turn_enter = 1.2;
  want.lfh.check.rollouts = 32;
  want.lfh.check.footprint.padding = 0.05;
  want.lfh.recovery.backup_cycles = 0;
  want.hlsd.safety = true;
  want.hlsd.max_speed = 1.25;
  want.hlsd.recovery.turn_speed = 0.5;
  want.dwa.limits.v_max = 1.0;
  want.dwa.max_speed = 0.8;
  want.dwa.min_speed = -0.1;
  want.dwa.v_samples = 7;
  want.dwa.footprint.width = 0.5;
  want.dwa.normalization = DwaNormalization::kSum;
  want.dwa.link_distance = 0.0;
  ExpectEqual(*c, want);
}

TEST(PlannerConfigTest, FieldsApplyOverNonDefaultDefaults) {
  PlannerConfig defaults;
  defaults.hlsd.max_speed = 0.7;
  defaults.dwa.normalization = DwaNormalization::kSum;
  absl::StatusOr<PlannerConfig> c = ParsePlannerConfig(
      "hlsd { goal_tolerance: 0.5 }\ndwa { normalization: NORMALIZATION_UNSPECIFIED }", "x",
      defaults);
  ASSERT_TRUE(c.ok()) << c.status();
  PlannerConfig want = defaults;
  want.hlsd.goal_tolerance = 0.5;  // UNSPECIFIED keeps the (non-default) kSum
  ExpectEqual(*c, want);
  c = ParsePlannerConfig("dwa { normalization: NORMALIZATION_MIN_MAX }", "x", defaults);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->dwa.normalization, DwaNormalization::kMinMax);
}

// --- Errors. ---

TEST(PlannerConfigTest, UnknownKeysAreErrorsWithTheirPosition) {
  absl::StatusOr<PlannerConfig> c =
      ParsePlannerConfig("lfh {\n  check {\n    rolouts: 3\n  }\n}\n", "my.textproto", {});
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(c.status()).find("my.textproto: 3:"), std::string::npos) << c.status();
  EXPECT_NE(Message(c.status()).find("rolouts"), std::string::npos) << c.status();
  // The hallucination's other settings (and the LiDAR, which is the model's) are not keys.
  c = ParsePlannerConfig("lfh { hallucination { flip: false } }", "f", {});
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument) << c.status();
  c = ParsePlannerConfig("lfh { hallucination { lidar { beams: 10 } } }", "f", {});
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument) << c.status();

  absl::StatusOr<NavigatorConfig> n =
      ParseNavigationConfig("grid { resolution: 0.1 }\nreplan_period: 1\n", "nav.textproto", {});
  ASSERT_EQ(n.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(n.status()).find("nav.textproto: 2:"), std::string::npos) << n.status();
  EXPECT_NE(Message(n.status()).find("replan_period"), std::string::npos) << n.status();
}

TEST(PlannerConfigTest, SyntaxAndTypeErrorsGiveTheirPosition) {
  absl::StatusOr<PlannerConfig> c = ParsePlannerConfig("hlsd {\n  max_speed: 1.0\n", "s", {});
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(c.status()).find("s: 3:1: "), std::string::npos) << c.status();
  c = ParsePlannerConfig("lfh { smoothing_window: 1.5 }", "t", {});
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(c.status()).find("t: 1:"), std::string::npos) << c.status();
  c = ParsePlannerConfig("lfh { plan_locally: maybe }", "t", {});
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument) << c.status();
  c = ParsePlannerConfig("dwa { normalization: MEDIAN }", "t", {});
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(c.status()).find("t: 1:"), std::string::npos) << c.status();
  c = ParsePlannerConfig("dwa { normalization: 7 }", "t", {});  // no such value
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument) << c.status();

  absl::StatusOr<NavigatorConfig> n = ParseNavigationConfig("grid { size_cells: 1e3 }", "n", {});
  EXPECT_EQ(n.status().code(), absl::StatusCode::kInvalidArgument) << n.status();
  n = ParseNavigationConfig("goal_tolerance 1.0 }", "n", {});
  ASSERT_EQ(n.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(Message(n.status()).find("n: 1:"), std::string::npos) << n.status();
}

TEST(PlannerConfigTest, InvalidValuesAreRejectedNamingTheFile) {
  auto parse = [](const char* text) {
    return ParsePlannerConfig(text, "cfg.textproto", PlannerConfig{}).status();
  };
  ExpectInvalid(parse("lfh { smoothing_window: 18 }"), "cfg.textproto", "lfh smoothing_window");
  EXPECT_EQ(Message(parse("lfh { smoothing_window: 18 }")).rfind("cfg.textproto: lfh smoothing", 0),
            0u);
  ExpectInvalid(parse("lfh { smoothing_window: 3 smoothing_order: 3 }"), "cfg.textproto",
                "smoothing_order");
  ExpectInvalid(parse("lfh { max_speed: -1 }"), "cfg.textproto", "lfh speed_scale and max_speed");
  ExpectInvalid(parse("lfh { turn_exit: 2 }"), "cfg.textproto", "lfh turn thresholds");
  ExpectInvalid(parse("lfh { local_grid { resolution: 0 } }"), "cfg.textproto",
                "lfh.local_grid: GridConfig.resolution");
  ExpectInvalid(parse("lfh { local_planner { inflation_radius: 0.1 } }"), "cfg.textproto",
                "lfh.local_planner: ");
  ExpectInvalid(parse("lfh { hallucination { plan { horizon_s: -1 } } }"), "cfg.textproto",
                "lfh.hallucination: ");
  ExpectInvalid(parse("lfh { check { footprint { width: 0 } } }"), "cfg.textproto", "lfh.check: ");
  ExpectInvalid(parse("lfh { recovery { backup_speed: 0.2 } }"), "cfg.textproto",
                "lfh.recovery: recovery backup_speed");
  ExpectInvalid(parse("hlsd { max_speed: -0.5 }"), "cfg.textproto", "hlsd max_speed");
  ExpectInvalid(parse("hlsd { max_speed: nan }"), "cfg.textproto", "hlsd max_speed");
  ExpectInvalid(parse("hlsd { check { slow_factor: 1 } }"), "cfg.textproto",
                "hlsd.check: safety check slow_factor");
  ExpectInvalid(parse("dwa { max_speed: -1 }"), "cfg.textproto", "dwa max_speed");
  ExpectInvalid(parse("dwa { max_speed: 3 }"), "cfg.textproto", "limits.v_max");  // > v_max 2
  ExpectInvalid(parse("dwa { limits { v_min: 0.5 } }"), "cfg.textproto", "dwa.limits: ");
  ExpectInvalid(parse("dwa { footprint { length: -1 } }"), "cfg.textproto", "dwa.footprint: ");
  ExpectInvalid(parse("dwa { v_samples: 0 }"), "cfg.textproto", "dwa v_samples");
  ExpectInvalid(parse("dwa { sim_step: 5 }"), "cfg.textproto", "sim_step");
}

TEST(PlannerConfigTest, AMissingFileIsNotFoundNamingIt) {
  const std::string path = "/nonexistent/planner.textproto";
  absl::StatusOr<PlannerConfig> c = LoadPlannerConfig(path, PlannerConfig{});
  EXPECT_EQ(c.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(Message(c.status()).find(path), std::string::npos) << c.status();
  const std::string nav = "/nonexistent/navigation.textproto";
  absl::StatusOr<NavigatorConfig> n = LoadNavigationConfig(nav, NavigatorConfig{});
  EXPECT_EQ(n.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(Message(n.status()).find(nav), std::string::npos) << n.status();
}

TEST(PlannerConfigTest, ErrorsInAFileNameIt) {
  const std::string path = SourcePath("config/pipeline.textproto");  // another schema
  absl::StatusOr<PlannerConfig> c = LoadPlannerConfig(path, PlannerConfig{});
  ASSERT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Message(c.status()).rfind(path + ": ", 0), 0u) << c.status();
}

}  // namespace
}  // namespace mirage::proto_convert
