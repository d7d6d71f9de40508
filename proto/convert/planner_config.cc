#include "proto/convert/planner_config.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/atomic_file.h"
#include "mirage/config/v1/navigation.pb.h"
#include "mirage/config/v1/planner.pb.h"
#include "proto/convert/config_text.h"

namespace mirage::proto_convert {
namespace {

namespace pb = ::mirage::config::v1;

void ApplyGrid(const pb::GridConfig& m, navigation::GridConfig* g) {
  MIRAGE_APPLY(m, resolution, g->resolution);
  MIRAGE_APPLY(m, size_cells, g->size_cells);
  MIRAGE_APPLY(m, hit_log_odds, g->hit_log_odds);
  MIRAGE_APPLY(m, miss_log_odds, g->miss_log_odds);
  MIRAGE_APPLY(m, min_log_odds, g->min_log_odds);
  MIRAGE_APPLY(m, max_log_odds, g->max_log_odds);
  MIRAGE_APPLY(m, occupied_log_odds, g->occupied_log_odds);
  MIRAGE_APPLY(m, max_trace_range, g->max_trace_range);
}

void ApplyGridPlanner(const pb::GridPlannerConfig& m, navigation::GridPlannerConfig* p) {
  MIRAGE_APPLY(m, robot_radius, p->robot_radius);
  MIRAGE_APPLY(m, inflation_radius, p->inflation_radius);
  MIRAGE_APPLY(m, inflation_weight, p->inflation_weight);
  MIRAGE_APPLY(m, unknown_cost, p->unknown_cost);
  MIRAGE_APPLY(m, path_spacing, p->path_spacing);
}

void ApplyProgress(const pb::ProgressConfig& m, navigation::ProgressConfig* p) {
  MIRAGE_APPLY(m, window_s, p->window_s);
  MIRAGE_APPLY(m, min_progress_m, p->min_progress_m);
}

void ApplySafety(const pb::SafetyConfig& m, planning::SafetyConfig* s) {
  MIRAGE_APPLY(m, rollouts, s->rollouts);
  MIRAGE_APPLY(m, steps, s->steps);
  MIRAGE_APPLY(m, step_duration_s, s->step_s);
  MIRAGE_APPLY(m, v_noise, s->v_noise);
  MIRAGE_APPLY(m, w_noise, s->w_noise);
  ApplyFootprint(m.footprint(), &s->footprint);
  MIRAGE_APPLY(m, points_per_side, s->points_per_side);
  MIRAGE_APPLY(m, max_collision_probability, s->max_collision_probability);
  MIRAGE_APPLY(m, slow_factor, s->slow_factor);
  MIRAGE_APPLY(m, min_speed, s->min_speed);
}

void ApplyRecovery(const pb::RecoveryConfig& m, planning::RecoveryConfig* r) {
  MIRAGE_APPLY(m, turn_cycles, r->turn_cycles);
  MIRAGE_APPLY(m, turn_speed, r->turn_speed);
  MIRAGE_APPLY(m, backup_cycles, r->backup_cycles);
  MIRAGE_APPLY(m, backup_speed, r->backup_speed);
}

void ApplyLfh(const pb::LfhConfig& m, planning::LfhConfig* c) {
  MIRAGE_APPLY(m, plan_locally, c->plan_locally);
  ApplyGrid(m.local_grid(), &c->local_grid);
  ApplyGridPlanner(m.local_planner(), &c->local_planner);
  MIRAGE_APPLY(m, smoothing_window, c->smoothing_window);
  MIRAGE_APPLY(m, smoothing_order, c->smoothing_order);
  MIRAGE_APPLY(m, local_goal_distance, c->local_goal_distance);
  MIRAGE_APPLY(m, hallucinate, c->hallucinate);
  ApplyPlan(m.hallucination().plan(), &c->hallucination.plan);
  ApplyFootprint(m.hallucination().footprint(), &c->hallucination.footprint);
  MIRAGE_APPLY(m, turn_in_place, c->turn_in_place);
  MIRAGE_APPLY(m, turn_enter, c->turn_enter);
  MIRAGE_APPLY(m, turn_exit, c->turn_exit);
  MIRAGE_APPLY(m, turn_lookahead, c->turn_lookahead);
  MIRAGE_APPLY(m, turn_gain, c->turn_gain);
  MIRAGE_APPLY(m, turn_speed, c->turn_speed);
  MIRAGE_APPLY(m, speed_modulation, c->speed_modulation);
  MIRAGE_APPLY(m, speed_scale, c->speed_scale);
  MIRAGE_APPLY(m, max_speed, c->max_speed);
  ApplySafety(m.check(), &c->check);
  MIRAGE_APPLY(m, recovery_enabled, c->recovery_enabled);
  ApplyRecovery(m.recovery(), &c->recovery);
  MIRAGE_APPLY(m, goal_tolerance, c->goal_tolerance);
}

void ApplyHlsd(const pb::HlsdConfig& m, planning::HlsdConfig* c) {
  MIRAGE_APPLY(m, safety, c->safety);
  MIRAGE_APPLY(m, max_speed, c->max_speed);
  MIRAGE_APPLY(m, local_goal_distance, c->local_goal_distance);
  MIRAGE_APPLY(m, goal_tolerance, c->goal_tolerance);
  ApplySafety(m.check(), &c->check);
  ApplyRecovery(m.recovery(), &c->recovery);
}

absl::Status ApplyDwa(const pb::DwaConfig& m, planning::DwaConfig* c) {
  ApplyLimits(m.limits(), &c->limits);
  MIRAGE_APPLY(m, max_speed, c->max_speed);
  MIRAGE_APPLY(m, min_speed, c->min_speed);
  MIRAGE_APPLY(m, control_period, c->control_period);
  MIRAGE_APPLY(m, v_samples, c->v_samples);
  MIRAGE_APPLY(m, w_samples, c->w_samples);
  MIRAGE_APPLY(m, sim_time, c->sim_time);
  MIRAGE_APPLY(m, sim_step, c->sim_step);
  MIRAGE_APPLY(m, sim_granularity, c->sim_granularity);
  ApplyFootprint(m.footprint(), &c->footprint);
  MIRAGE_APPLY(m, heading_weight, c->heading_weight);
  MIRAGE_APPLY(m, clearance_weight, c->clearance_weight);
  MIRAGE_APPLY(m, velocity_weight, c->velocity_weight);
  MIRAGE_APPLY(m, path_weight, c->path_weight);
  MIRAGE_APPLY(m, forward_point_distance, c->forward_point_distance);
  MIRAGE_APPLY(m, clearance_cap, c->clearance_cap);
  MIRAGE_APPLY(m, local_goal_distance, c->local_goal_distance);
  MIRAGE_APPLY(m, goal_tolerance, c->goal_tolerance);
  switch (m.normalization()) {
    case pb::DwaConfig::NORMALIZATION_UNSPECIFIED:
      break;  // keep the default
    case pb::DwaConfig::NORMALIZATION_MIN_MAX:
      c->normalization = planning::DwaNormalization::kMinMax;
      break;
    case pb::DwaConfig::NORMALIZATION_SUM:
      c->normalization = planning::DwaNormalization::kSum;
      break;
    default:  // an open proto3 enum also accepts numbers it does not name
      return absl::InvalidArgumentError(
          absl::StrCat("dwa normalization ", static_cast<int>(m.normalization()),
                       " is not NORMALIZATION_MIN_MAX or NORMALIZATION_SUM"));
  }
  MIRAGE_APPLY(m, recovery_w, c->recovery_w);
  MIRAGE_APPLY(m, link_distance, c->link_distance);
  MIRAGE_APPLY(m, grid_resolution, c->grid_resolution);
  return absl::OkStatus();
}

void ApplyNavigation(const pb::NavigationConfig& m, navigation::NavigatorConfig* c) {
  ApplyGrid(m.grid(), &c->grid);
  ApplyGridPlanner(m.planner(), &c->planner);
  MIRAGE_APPLY(m, replan_period_s, c->replan_period_s);
  MIRAGE_APPLY(m, blocked_lookahead_m, c->blocked_lookahead_m);
  MIRAGE_APPLY(m, goal_tolerance, c->goal_tolerance);
  ApplyProgress(m.progress(), &c->progress);
}

#undef MIRAGE_APPLY

// 'status' with the config section it came from ("lfh.local_grid: ..."), if any.
absl::Status In(absl::string_view section, const absl::Status& status) {
  if (status.ok() || section.empty()) return status;
  return absl::InvalidArgumentError(absl::StrCat(section, ": ", status.message()));
}

// The parts whose own messages do not say where they sit are checked first with their section;
// each struct's Validate() then has the last word.
absl::Status ValidatePlanners(const planning::PlannerConfig& c) {
  const std::pair<const char*, absl::Status> parts[] = {
      {"lfh.local_grid", c.lfh.local_grid.Validate()},
      {"lfh.local_planner", c.lfh.local_planner.Validate()},
      {"lfh.hallucination", c.lfh.hallucination.Validate()},
      {"lfh.check", c.lfh.check.Validate()},
      {"lfh.recovery", c.lfh.recovery.Validate()},
      {"", c.lfh.Validate()},  // its messages start with "lfh"
      {"hlsd.check", c.hlsd.check.Validate()},
      {"hlsd.recovery", c.hlsd.recovery.Validate()},
      {"", c.hlsd.Validate()},  // its messages start with "hlsd"
      {"dwa.limits", c.dwa.limits.Validate()},
      {"dwa.footprint", c.dwa.footprint.Validate()},
      {"", c.dwa.Validate()},  // its messages start with "dwa"
  };
  for (const auto& [section, status] : parts) {
    if (!status.ok()) return In(section, status);
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<planning::PlannerConfig> ApplyPlannerConfig(
    const pb::PlannerConfig& config, absl::string_view name,
    const planning::PlannerConfig& defaults) {
  planning::PlannerConfig c = defaults;
  ApplyLfh(config.lfh(), &c.lfh);
  ApplyHlsd(config.hlsd(), &c.hlsd);
  if (absl::Status s = ApplyDwa(config.dwa(), &c.dwa); !s.ok())
    return ConfigError(name, s.message());
  if (absl::Status s = ValidatePlanners(c); !s.ok()) return ConfigError(name, s.message());
  return c;
}

absl::StatusOr<planning::PlannerConfig> ParsePlannerConfig(
    absl::string_view text, absl::string_view name, const planning::PlannerConfig& defaults) {
  pb::PlannerConfig config;
  if (absl::Status s = ParseConfigText(text, name, &config); !s.ok()) return s;
  return ApplyPlannerConfig(config, name, defaults);
}

absl::StatusOr<planning::PlannerConfig> LoadPlannerConfig(const std::string& path,
                                                          const planning::PlannerConfig& defaults) {
  if (path.empty()) return ParsePlannerConfig("", "built-in defaults", defaults);
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return text.status();
  return ParsePlannerConfig(*text, path, defaults);
}

absl::StatusOr<navigation::NavigatorConfig> ApplyNavigationConfig(
    const pb::NavigationConfig& config, absl::string_view name,
    const navigation::NavigatorConfig& defaults) {
  navigation::NavigatorConfig c = defaults;
  ApplyNavigation(config, &c);
  if (absl::Status s = c.Validate(); !s.ok()) return ConfigError(name, s.message());
  return c;
}

absl::StatusOr<navigation::NavigatorConfig> ParseNavigationConfig(
    absl::string_view text, absl::string_view name, const navigation::NavigatorConfig& defaults) {
  pb::NavigationConfig config;
  if (absl::Status s = ParseConfigText(text, name, &config); !s.ok()) return s;
  return ApplyNavigationConfig(config, name, defaults);
}

absl::StatusOr<navigation::NavigatorConfig> LoadNavigationConfig(
    const std::string& path, const navigation::NavigatorConfig& defaults) {
  if (path.empty()) return ParseNavigationConfig("", "built-in defaults", defaults);
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseNavigationConfig(*text, path, defaults);
}

}  // namespace mirage::proto_convert
