#ifndef MIRAGE_TESTS_PROTO_CONFIG_FIELDS_H_
#define MIRAGE_TESTS_PROTO_CONFIG_FIELDS_H_

#include <gtest/gtest.h>

#include <string>

#include "absl/status/status.h"
#include "core/navigation/navigator.h"
#include "core/planning/planner_factory.h"

// The config tests' view of every field of PlannerConfig and NavigatorConfig: visitors that
// compare or perturb them all, and the checks built on them.
namespace mirage::testing {

inline std::string Message(const absl::Status& s) { return std::string(s.message()); }

inline std::string SourcePath(const std::string& relative) {
  return std::string(MIRAGE_SOURCE_DIR) + "/" + relative;
}

// Each Visit* function calls v(name, x.field, y.field) for every field of a config struct, so
// one list of fields serves both comparison and perturbation ('S' is const or not). A field
// added to a struct must be added here, to the .proto, to planner_config.cc and to the shipped
// file; the size checks below are a reminder.
#define MIRAGE_FIELD(f) v(p + #f, x.f, y.f)

template <typename S, typename V>
void VisitFootprint(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(length);
  MIRAGE_FIELD(width);
  MIRAGE_FIELD(padding);
  MIRAGE_FIELD(centre_offset_x);
}

template <typename S, typename V>
void VisitLimits(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(v_min);
  MIRAGE_FIELD(v_max);
  MIRAGE_FIELD(w_max);
  MIRAGE_FIELD(linear_accel);
  MIRAGE_FIELD(angular_accel);
}

template <typename S, typename V>
void VisitPlan(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(horizon_s);
  MIRAGE_FIELD(horizon_length_m);
  MIRAGE_FIELD(pose_spacing_m);
  MIRAGE_FIELD(yaw_spacing_rad);
}

template <typename S, typename V>
void VisitGrid(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(resolution);
  MIRAGE_FIELD(size_cells);
  MIRAGE_FIELD(hit_log_odds);
  MIRAGE_FIELD(miss_log_odds);
  MIRAGE_FIELD(min_log_odds);
  MIRAGE_FIELD(max_log_odds);
  MIRAGE_FIELD(occupied_log_odds);
  MIRAGE_FIELD(max_trace_range);
}

template <typename S, typename V>
void VisitGridPlanner(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(robot_radius);
  MIRAGE_FIELD(inflation_radius);
  MIRAGE_FIELD(inflation_weight);
  MIRAGE_FIELD(unknown_cost);
  MIRAGE_FIELD(path_spacing);
}

template <typename S, typename V>
void VisitProgress(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(window_s);
  MIRAGE_FIELD(min_progress_m);
}

template <typename S, typename V>
void VisitSafety(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(rollouts);
  MIRAGE_FIELD(steps);
  MIRAGE_FIELD(step_s);
  MIRAGE_FIELD(v_noise);
  MIRAGE_FIELD(w_noise);
  VisitFootprint(x.footprint, y.footprint, p + "footprint.", v);
  MIRAGE_FIELD(points_per_side);
  MIRAGE_FIELD(max_collision_probability);
  MIRAGE_FIELD(slow_factor);
  MIRAGE_FIELD(min_speed);
}

template <typename S, typename V>
void VisitRecovery(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(turn_cycles);
  MIRAGE_FIELD(turn_speed);
  MIRAGE_FIELD(backup_cycles);
  MIRAGE_FIELD(backup_speed);
}

// The hallucination's plan and footprint only: the rest is not in the file (the comparison
// below checks it through Describe()).
template <typename S, typename V>
void VisitLfh(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(plan_locally);
  VisitGrid(x.local_grid, y.local_grid, p + "local_grid.", v);
  VisitGridPlanner(x.local_planner, y.local_planner, p + "local_planner.", v);
  MIRAGE_FIELD(smoothing_window);
  MIRAGE_FIELD(smoothing_order);
  MIRAGE_FIELD(local_goal_distance);
  MIRAGE_FIELD(hallucinate);
  VisitPlan(x.hallucination.plan, y.hallucination.plan, p + "hallucination.plan.", v);
  VisitFootprint(x.hallucination.footprint, y.hallucination.footprint,
                 p + "hallucination.footprint.", v);
  MIRAGE_FIELD(turn_in_place);
  MIRAGE_FIELD(turn_enter);
  MIRAGE_FIELD(turn_exit);
  MIRAGE_FIELD(turn_lookahead);
  MIRAGE_FIELD(turn_gain);
  MIRAGE_FIELD(turn_speed);
  MIRAGE_FIELD(speed_modulation);
  MIRAGE_FIELD(speed_scale);
  MIRAGE_FIELD(max_speed);
  VisitSafety(x.check, y.check, p + "check.", v);
  MIRAGE_FIELD(recovery_enabled);
  VisitRecovery(x.recovery, y.recovery, p + "recovery.", v);
  MIRAGE_FIELD(goal_tolerance);
}

template <typename S, typename V>
void VisitHlsd(S& x, S& y, const std::string& p, V& v) {
  MIRAGE_FIELD(safety);
  MIRAGE_FIELD(max_speed);
  MIRAGE_FIELD(local_goal_distance);
  MIRAGE_FIELD(goal_tolerance);
  VisitSafety(x.check, y.check, p + "check.", v);
  VisitRecovery(x.recovery, y.recovery, p + "recovery.", v);
}

template <typename S, typename V>
void VisitDwa(S& x, S& y, const std::string& p, V& v) {
  VisitLimits(x.limits, y.limits, p + "limits.", v);
  MIRAGE_FIELD(max_speed);
  MIRAGE_FIELD(min_speed);
  MIRAGE_FIELD(control_period);
  MIRAGE_FIELD(v_samples);
  MIRAGE_FIELD(w_samples);
  MIRAGE_FIELD(sim_time);
  MIRAGE_FIELD(sim_step);
  MIRAGE_FIELD(sim_granularity);
  VisitFootprint(x.footprint, y.footprint, p + "footprint.", v);
  MIRAGE_FIELD(heading_weight);
  MIRAGE_FIELD(clearance_weight);
  MIRAGE_FIELD(velocity_weight);
  MIRAGE_FIELD(path_weight);
  MIRAGE_FIELD(forward_point_distance);
  MIRAGE_FIELD(clearance_cap);
  MIRAGE_FIELD(local_goal_distance);
  MIRAGE_FIELD(goal_tolerance);
  MIRAGE_FIELD(normalization);
  MIRAGE_FIELD(recovery_w);
  MIRAGE_FIELD(link_distance);
  MIRAGE_FIELD(grid_resolution);
}

template <typename S, typename V>
void VisitPlanner(S& x, S& y, V& v) {
  VisitLfh(x.lfh, y.lfh, "lfh.", v);
  VisitHlsd(x.hlsd, y.hlsd, "hlsd.", v);
  VisitDwa(x.dwa, y.dwa, "dwa.", v);
}

template <typename S, typename V>
void VisitNavigator(S& x, S& y, V& v) {
  const std::string p;
  VisitGrid(x.grid, y.grid, "grid.", v);
  VisitGridPlanner(x.planner, y.planner, "planner.", v);
  MIRAGE_FIELD(replan_period_s);
  MIRAGE_FIELD(blocked_lookahead_m);
  MIRAGE_FIELD(goal_tolerance);
  VisitProgress(x.progress, y.progress, "progress.", v);
}

#undef MIRAGE_FIELD

// Reminders that the field lists above (and the schema) must grow with the structs (LP64).
static_assert(sizeof(planning::LfhConfig) == 584, "LfhConfig changed: update the config schema");
static_assert(sizeof(planning::HlsdConfig) == 160, "HlsdConfig changed: update the schema");
static_assert(sizeof(planning::DwaConfig) == 224, "DwaConfig changed: update the schema");
static_assert(sizeof(navigation::NavigatorConfig) == 144,
              "NavigatorConfig changed: update the schema");

// Expects every field equal (exactly: the shipped values are the defaults' literals); counts
// the fields and the differences.
struct Compare {
  int fields = 0;
  int differences = 0;
  void operator()(const std::string& name, double a, double b) { Check(name, a == b, a, b); }
  void operator()(const std::string& name, int a, int b) { Check(name, a == b, a, b); }
  void operator()(const std::string& name, bool a, bool b) { Check(name, a == b, a, b); }
  void operator()(const std::string& name, planning::DwaNormalization a,
                  planning::DwaNormalization b) {
    Check(name, a == b, static_cast<int>(a), static_cast<int>(b));
  }
  template <typename T>
  void Check(const std::string& name, bool equal, T a, T b) {
    ++fields;
    if (!equal) {
      ++differences;
      if (expect) ADD_FAILURE() << name << ": " << a << " != " << b;
    }
  }
  bool expect = true;  // false: only count
};

// Changes every field to another value (not necessarily a valid one).
struct Perturb {
  void operator()(const std::string&, double& a, double&) { a = a * 2.0 + 1.0; }
  void operator()(const std::string&, int& a, int&) { a += 3; }
  void operator()(const std::string&, bool& a, bool&) { a = !a; }
  void operator()(const std::string&, planning::DwaNormalization& a, planning::DwaNormalization&) {
    a = a == planning::DwaNormalization::kMinMax ? planning::DwaNormalization::kSum
                                                 : planning::DwaNormalization::kMinMax;
  }
};

inline void ExpectEqual(const planning::PlannerConfig& a, const planning::PlannerConfig& b) {
  Compare compare;
  VisitPlanner(a, b, compare);
  EXPECT_EQ(a.lfh.hallucination.Describe(), b.lfh.hallucination.Describe());
}

inline void ExpectEqual(const navigation::NavigatorConfig& a,
                        const navigation::NavigatorConfig& b) {
  Compare compare;
  VisitNavigator(a, b, compare);
}

// Every field different from the defaults (checked by counting).
template <typename C, typename Visit>
C PerturbedDefaults(Visit visit) {
  C c;
  Perturb perturb;
  visit(c, c, perturb);
  Compare compare;
  compare.expect = false;
  const C& perturbed = c;
  const C d;
  visit(perturbed, d, compare);
  EXPECT_GT(compare.fields, 10);
  EXPECT_EQ(compare.differences, compare.fields);
  return c;
}

inline planning::PlannerConfig PerturbedPlanner() {
  return PerturbedDefaults<planning::PlannerConfig>(
      [](auto& x, auto& y, auto& v) { VisitPlanner(x, y, v); });
}

inline navigation::NavigatorConfig PerturbedNavigator() {
  return PerturbedDefaults<navigation::NavigatorConfig>(
      [](auto& x, auto& y, auto& v) { VisitNavigator(x, y, v); });
}

// InvalidArgument naming the file and containing 'reason'.
inline void ExpectInvalid(const absl::Status& s, const std::string& file,
                          const std::string& reason) {
  ASSERT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_EQ(Message(s).rfind(file + ": ", 0), 0u) << s;
  EXPECT_NE(Message(s).find(reason), std::string::npos) << s;
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_PROTO_CONFIG_FIELDS_H_
