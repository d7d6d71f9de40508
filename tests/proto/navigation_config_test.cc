#include "proto/convert/planner_config.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/proto/config_fields.h"

namespace mirage::proto_convert {
namespace {

using navigation::NavigatorConfig;
using testing::ExpectEqual;
using testing::ExpectInvalid;
using testing::PerturbedNavigator;
using testing::SourcePath;

// --- The shipped files. ---

TEST(NavigationConfigTest, TheShippedFileEqualsTheDefaults) {
  absl::StatusOr<NavigatorConfig> c =
      LoadNavigationConfig(SourcePath("config/navigation.textproto"), NavigatorConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, NavigatorConfig{});
}

TEST(NavigationConfigTest, TheShippedFileListsEveryField) {
  absl::StatusOr<NavigatorConfig> c =
      LoadNavigationConfig(SourcePath("config/navigation.textproto"), PerturbedNavigator());
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, NavigatorConfig{});
}

// --- Parsing over defaults. ---

TEST(NavigationConfigTest, APartialFileChangesOnlyItsFields) {
  absl::StatusOr<NavigatorConfig> c = ParseNavigationConfig(
      "grid { resolution: 0.1 size_cells: 200 }\nplanner { unknown_cost: 0.5 }\n"
      "goal_tolerance: 0.5\nprogress { window_s: 5 }\n",
      "partial", NavigatorConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  NavigatorConfig want;
  want.grid.resolution = 0.1;
  want.grid.size_cells = 200;
  want.planner.unknown_cost = 0.5;
  want.goal_tolerance = 0.5;
  want.progress.window_s = 5.0;
  ExpectEqual(*c, want);
}

// --- Errors. ---

TEST(NavigationConfigTest, InvalidValuesAreRejectedNamingTheFile) {
  auto parse = [](const char* text) {
    return ParseNavigationConfig(text, "nav.textproto", NavigatorConfig{}).status();
  };
  ExpectInvalid(parse("grid { resolution: -0.05 }"), "nav.textproto",
                "NavigatorConfig.grid: GridConfig.resolution");
  ExpectInvalid(parse("grid { size_cells: 4 }"), "nav.textproto", "GridConfig.size_cells");
  ExpectInvalid(parse("grid { occupied_log_odds: 5 }"), "nav.textproto", "occupied_log_odds");
  ExpectInvalid(parse("planner { robot_radius: 0 }"), "nav.textproto", "NavigatorConfig.planner");
  ExpectInvalid(parse("progress { window_s: 0 }"), "nav.textproto", "NavigatorConfig.progress");
  ExpectInvalid(parse("replan_period_s: 0"), "nav.textproto", "replan_period_s");
  ExpectInvalid(parse("blocked_lookahead_m: inf"), "nav.textproto", "blocked_lookahead_m");
  ExpectInvalid(parse("goal_tolerance: -1"), "nav.textproto", "goal_tolerance");
}

}  // namespace
}  // namespace mirage::proto_convert
