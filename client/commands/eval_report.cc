// The files and the table `mirage eval` writes.
#include "client/commands/eval_report.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/common/atomic_file.h"
#include "core/common/json_string.h"
#include "core/common/version.h"

namespace mirage::client {
namespace {

// A finite double for JSON (non-finite values, which JSON cannot hold, become null).
std::string JsonNumber(double v) {
  return std::isfinite(v) ? absl::StrFormat("%.10g", v) : std::string("null");
}

}  // namespace

std::string TrajectoryName(int world, uint64_t seed) {
  return absl::StrFormat("world_%03d_seed_%d.csv", world, seed);
}

absl::Status WriteRunsCsv(const std::string& path, const std::vector<eval::RunRecord>& runs) {
  std::string csv =
      "world,seed,success,collision,timeout,time,score,score_4_8,path_length,plan_errors,"
      "follow,turn_in_place,slow_down,recovery,goal_reached,compute_us_p50,compute_us_p99,"
      "cycles,stuck_events,stuck_cycles,no_path_cycles,link_requests,link_lost,link_late,"
      "link_dropped,horizon_stops,onboard_slowed,onboard_stopped,rtt_p50_ms\n";
  for (const eval::RunRecord& r : runs) {
    absl::StrAppend(
        &csv, absl::StrFormat(
                  "%d,%d,%d,%d,%d,%.4f,%.6f,%.6f,%.4f,%d,%d,%d,%d,%d,%d,%.1f,%.1f,%d,%d,%d,%d,",
                  r.world, r.seed, r.result.success, r.result.collision, r.result.timeout,
                  r.result.time, r.result.score, r.result.score_4_8, r.path_length, r.plan_errors,
                  r.mode_counts[0], r.mode_counts[1], r.mode_counts[2], r.mode_counts[3],
                  r.mode_counts[4], r.compute_us_p50, r.compute_us_p99, r.cycles, r.stuck_events,
                  r.stuck_cycles, r.no_path_cycles));
    const eval::LinkStats& l = r.link;
    absl::StrAppend(
        &csv, absl::StrFormat("%d,%d,%d,%d,%d,%d,%d,%.1f\n", l.requests, l.lost, l.late, l.dropped,
                              l.horizon_stops, l.onboard_slowed, l.onboard_stopped, l.rtt_p50_ms));
  }
  return common::WriteFileAtomically(path, csv);
}

absl::Status WriteSummaryJson(const std::string& path, const EvalPolicy& policy,
                              const eval::Summary& s, const std::vector<eval::RunRecord>& runs,
                              const EvalContext& ctx, double wall_s) {
  const planning::PlannerInfo& info = policy.planner->info();
  std::string first_error;
  for (const eval::RunRecord& r : runs) {
    if (!r.first_error.empty()) {
      first_error = absl::StrFormat("world %d seed %d: %s", r.world, r.seed, r.first_error);
      break;
    }
  }
  std::vector<std::string> fields = {
      absl::StrCat("\"policy\": ", common::JsonString(policy.name)),
      absl::StrCat("\"policy_spec\": ", common::JsonString(policy.spec)),
      absl::StrCat("\"kind\": ", common::JsonString(info.kind)),
      absl::StrCat("\"model_version\": ", common::JsonString(info.version)),
      absl::StrCat("\"safety\": ", info.safety ? "true" : "false"),
      absl::StrCat("\"global_path\": ", ctx.options->no_global_path ? "false" : "true"),
      absl::StrCat("\"max_speed\": ", JsonNumber(ctx.options->max_speed)),
      absl::StrCat("\"sim\": ", common::JsonString(ctx.options->sim_model.sim)),
      absl::StrCat("\"outline\": ", common::JsonString(ctx.options->sim_model.outline)),
      absl::StrCat("\"physics_config\": ",
                   common::JsonString(ctx.options->sim_model.physics_config)),
      absl::StrCat("\"worlds\": [", absl::StrJoin(ctx.world_indices, ", "), "]"),
      absl::StrCat("\"worlds_dir\": ", common::JsonString(ctx.worlds_dir)),
      absl::StrCat("\"first_seed\": ", ctx.options->first_seed),
      absl::StrCat("\"seeds\": ", ctx.options->seeds),
      absl::StrCat("\"threads\": ", ctx.threads),
      absl::StrCat("\"runs\": ", s.runs),
      absl::StrCat("\"successes\": ", s.successes),
      absl::StrCat("\"collisions\": ", s.collisions),
      absl::StrCat("\"timeouts\": ", s.timeouts),
      absl::StrCat("\"success_rate\": ", JsonNumber(s.success_rate)),
      absl::StrCat("\"collision_rate\": ", JsonNumber(s.collision_rate)),
      absl::StrCat("\"timeout_rate\": ", JsonNumber(s.timeout_rate)),
      absl::StrCat("\"mean_time\": ", JsonNumber(s.mean_time)),
      absl::StrCat("\"mean_score\": ", JsonNumber(s.mean_score)),
      absl::StrCat("\"mean_score_4_8\": ", JsonNumber(s.mean_score_4_8)),
      absl::StrCat("\"mean_path_length\": ", JsonNumber(s.mean_path_length)),
      absl::StrCat("\"compute_us_p50\": ", JsonNumber(s.compute_us_p50)),
      absl::StrCat("\"compute_us_p99\": ", JsonNumber(s.compute_us_p99)),
      absl::StrCat("\"plan_errors\": ", s.plan_errors),
      absl::StrCat("\"runs_with_plan_errors\": ", s.runs_with_plan_errors),
      absl::StrCat("\"first_plan_error\": ", common::JsonString(first_error)),
      absl::StrCat("\"planner_config\": ", common::JsonString(ctx.options->config)),
      absl::StrCat("\"navigation_config\": ", common::JsonString(ctx.options->navigation_config)),
      absl::StrCat("\"command_line\": ", common::JsonString(ctx.command_line)),
      absl::StrCat("\"mirage_version\": ", common::JsonString(kMirageVersion)),
      absl::StrCat("\"wall_time_s\": ", JsonNumber(wall_s)),
  };
  return common::WriteFileAtomically(
      path, absl::StrCat("{\n  ", absl::StrJoin(fields, ",\n  "), "\n}\n"));
}

void PrintResultsTable(const std::vector<EvalPolicy>& policies,
                       const std::vector<eval::Summary>& summaries) {
  std::printf("%-22s %5s %8s %9s %8s %10s %7s %9s\n", "policy", "runs", "success", "collision",
              "timeout", "mean time", "score", "score 4-8");
  for (size_t k = 0; k < policies.size(); ++k) {
    const eval::Summary& s = summaries[k];
    std::printf("%-22s %5d %8.3f %9.3f %8.3f %8.2f s %7.4f %9.4f\n", policies[k].name.c_str(),
                s.runs, s.success_rate, s.collision_rate, s.timeout_rate, s.mean_time, s.mean_score,
                s.mean_score_4_8);
  }
  std::printf(
      "(success/collision/timeout: fractions of runs; mean time over successes, BARN "
      "timer; scores: mean over runs, 2-8 and 4-8 clips)\n");
}

}  // namespace mirage::client
