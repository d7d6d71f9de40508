#ifndef MIRAGE_PROTO_CONVERT_PLANNER_CONFIG_H_
#define MIRAGE_PROTO_CONVERT_PLANNER_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/navigation/navigator.h"
#include "core/planning/planner_factory.h"
#include "mirage/config/v1/planner.pb.h"

namespace mirage::proto_convert {

// Parses text-proto (mirage.config.v1.PlannerConfig) over 'defaults': present fields replace
// defaults, absent ones keep them (an UNSPECIFIED enum too). Unknown fields and syntax errors
// are InvalidArgument with 'name', line and column; the result is validated (LfhConfig,
// HlsdConfig and DwaConfig::Validate; InvalidArgument with 'name' and the reason). The LfH
// LiDAR layout is not in the file: the model supplies it when the planner is made.
absl::StatusOr<planning::PlannerConfig> ParsePlannerConfig(absl::string_view text,
                                                           absl::string_view name,
                                                           const planning::PlannerConfig& defaults);

// The same for a parsed message (e.g. the planner section of a server config); errors name
// 'name'.
absl::StatusOr<planning::PlannerConfig> ApplyPlannerConfig(const config::v1::PlannerConfig& config,
                                                           absl::string_view name,
                                                           const planning::PlannerConfig& defaults);

// Reads and parses a planner config file; an empty path gives the validated defaults.
absl::StatusOr<planning::PlannerConfig> LoadPlannerConfig(const std::string& path,
                                                          const planning::PlannerConfig& defaults);

// The same for mirage.config.v1.NavigationConfig (validated by NavigatorConfig::Validate).
absl::StatusOr<navigation::NavigatorConfig> ParseNavigationConfig(
    absl::string_view text, absl::string_view name, const navigation::NavigatorConfig& defaults);

// The same for a parsed message (e.g. the navigation section of a bridge config).
absl::StatusOr<navigation::NavigatorConfig> ApplyNavigationConfig(
    const config::v1::NavigationConfig& config, absl::string_view name,
    const navigation::NavigatorConfig& defaults);

// Reads and parses a navigation config file; an empty path gives the validated defaults.
absl::StatusOr<navigation::NavigatorConfig> LoadNavigationConfig(
    const std::string& path, const navigation::NavigatorConfig& defaults);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_PLANNER_CONFIG_H_
