// `mirage eval`: closed-loop evaluation of planners on BARN worlds.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/eval_report.h"
#include "client/render/world_map.h"
#include "core/eval/evaluation.h"
#include "core/planning/planner_factory.h"
#include "core/sim/barn_paths.h"
#include "proto/convert/model_file.h"
#include "proto/convert/planner_config.h"
#include "proto/convert/sim_model_flags.h"

namespace mirage::client {
namespace {

namespace fs = std::filesystem;

// Pictures are drawn by default for evaluations of up to this many worlds.
constexpr size_t kAutoPictureWorlds = 20;

// The worlds folder when --worlds is not given: the BARN folder's worlds/ (data/barn of the
// repository, or $MIRAGE_BARN_DIR).
std::string DefaultWorldsDir() { return sim::DefaultBarnDir() + "/worlds"; }

// The process's own command line (Linux /proc), arguments with spaces quoted.
std::string CommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);  // not a regular file: no ReadFile
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args = absl::StrSplit(raw, '\0', absl::SkipEmpty());
  for (std::string& a : args) {
    if (a.find_first_of(" \t'\"") != std::string::npos) a = "'" + a + "'";
  }
  return absl::StrJoin(args, " ");
}

// The world indices of 'dir' (files world_NNN.txt), ascending.
absl::StatusOr<std::map<int, std::string>> ListWorlds(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return absl::NotFoundError(absl::StrCat(
        "worlds folder '", dir, "' not found (give --worlds DIR with the world_NNN.txt files)"));
  }
  std::map<int, std::string> worlds;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    int index = 0;
    if (name.size() > 10 && name.rfind("world_", 0) == 0 &&
        name.compare(name.size() - 4, 4, ".txt") == 0 &&
        absl::SimpleAtoi(name.substr(6, name.size() - 10), &index) && index >= 0) {
      worlds[index] = e.path().string();
    }
  }
  if (ec) return absl::InternalError(absl::StrCat("cannot list '", dir, "': ", ec.message()));
  if (worlds.empty()) {
    return absl::NotFoundError(absl::StrCat("no world_NNN.txt files in '", dir, "'"));
  }
  return worlds;
}

// "1,2,4-10" -> {1, 2, 4, ..., 10}; every index must be one of 'available'.
absl::StatusOr<std::vector<int>> ParseWorldList(const std::string& list,
                                                const std::map<int, std::string>& available,
                                                const std::string& dir) {
  std::set<int> picked;
  for (absl::string_view item : absl::StrSplit(list, ',')) {
    const std::vector<absl::string_view> range = absl::StrSplit(item, '-');
    int lo = 0, hi = 0;
    // "N" reads N twice; "A-B" reads A and B.
    const bool ok = range.size() <= 2 && absl::SimpleAtoi(range.front(), &lo) &&
                    absl::SimpleAtoi(range.back(), &hi) && lo <= hi;
    if (!ok || lo < 0 || hi > 100000) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--world-list: '", item, "' is not an index or a range like 4-10 (in '", list, "')"));
    }
    if (lo == hi && available.count(lo) == 0) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "--world-list: world %d is not in '%s' (no world_%03d.txt)", lo, dir, lo));
    }
    // A range takes the worlds that exist in it (BARN holds some indices back).
    bool any = false;
    for (auto it = available.lower_bound(lo); it != available.end() && it->first <= hi; ++it) {
      picked.insert(it->first);
      any = true;
    }
    if (!any) {
      return absl::InvalidArgumentError(
          absl::StrFormat("--world-list: no world in %d-%d is in '%s'", lo, hi, dir));
    }
  }
  return std::vector<int>(picked.begin(), picked.end());
}

// 'base' is the planner config file's settings; 'safety' (--safety) turns on HLSD's safety
// layer on top of it.
absl::StatusOr<EvalPolicy> MakePolicy(const std::string& spec, const planning::PlannerConfig& base,
                                      bool safety) {
  planning::PlannerConfig config = base;
  if (safety) config.hlsd.safety = true;
  EvalPolicy p;
  p.spec = spec;
  absl::StatusOr<std::unique_ptr<planning::Planner>> planner;
  if (spec == "dwa") {
    planner = planning::MakeDwaPlanner(config);
  } else {
    std::error_code ec;
    if (!fs::is_regular_file(spec, ec)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--policy '", spec, "': no such model file (or use 'dwa')"));
    }
    absl::StatusOr<nn::Model> model = proto_convert::ReadModelFile(spec);
    if (!model.ok()) return model.status();
    auto shared = std::make_shared<const nn::Model>(std::move(*model));
    planner = planning::MakeModelPlanner(shared, config);
  }
  if (!planner.ok()) {
    return absl::Status(planner.status().code(),
                        absl::StrCat("--policy '", spec, "': ", planner.status().message()));
  }
  p.planner = std::move(*planner);
  const planning::PlannerInfo& info = p.planner->info();
  p.name = !info.name.empty() ? info.name : spec == "dwa" ? "dwa" : fs::path(spec).stem().string();
  if (info.safety && info.kind == "hlsd") p.name += "-safety";
  return p;
}

// "eval dwa: 12/40 runs (30%), 9 successes, 61.2 s elapsed, ETA 142.8 s" on stderr, refreshed
// in place on a terminal, otherwise at most every 5 s (and at the end).
class EvalProgress {
 public:
  EvalProgress(std::string label, bool quiet)
      : label_(std::move(label)),
        quiet_(quiet),
        tty_(isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()),
        last_print_(start_) {}

  void Update(int done, int total, int successes) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_print_).count() < (tty_ ? 0.2 : 5.0) &&
        done < total) {
      return;
    }
    last_print_ = now;
    const double elapsed = Elapsed();
    const double fraction = total > 0 ? static_cast<double>(done) / total : 1.0;
    const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "%s%s: %d/%d runs (%.0f%%), %d %s, %.1f s elapsed, ETA %.1f s%s",
                 tty_ ? "\r" : "", label_.c_str(), done, total, 100.0 * fraction, successes,
                 successes == 1 ? "success" : "successes", elapsed, eta, tty_ ? "\033[K" : "\n");
    printed_ = true;
  }
  void Finish() {
    if (quiet_) return;
    if (printed_ && tty_) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "%s: done in %.2f s\n", label_.c_str(), Elapsed());
  }
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string label_;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool printed_ = false;
};

absl::Status MakeDirs(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return absl::InternalError(absl::StrCat("cannot create '", dir, "': ", ec.message()));
  return absl::OkStatus();
}

// Evaluates one policy and writes its folder; the summary for the final table.
absl::StatusOr<eval::Summary> EvaluatePolicy(const EvalPolicy& policy,
                                             const std::vector<sim::BarnWorld>& worlds,
                                             const eval::ClosedLoopConfig& config, bool pictures,
                                             const EvalContext& ctx) {
  const EvalOptions& o = *ctx.options;
  const std::string dir = (fs::path(o.out) / policy.name).string();
  std::vector<std::string> dirs = {dir, dir + "/trajectories"};
  if (pictures) dirs.push_back(dir + "/pictures");
  for (const std::string& d : dirs) {
    if (absl::Status s = MakeDirs(d); !s.ok()) return s;
  }
  if (!o.quiet) {
    std::fprintf(stderr, "eval %s (%s, version %s): %zu worlds x %d seeds from %llu, %d threads\n",
                 policy.name.c_str(), policy.planner->info().kind.c_str(),
                 policy.planner->info().version.c_str(), worlds.size(), o.seeds,
                 static_cast<unsigned long long>(o.first_seed), ctx.threads);
  }
  EvalProgress progress(absl::StrCat("eval ", policy.name), o.quiet);
  int successes = 0;
  const std::vector<eval::RunRecord> runs =
      eval::Evaluate(worlds, *policy.planner, config, o.first_seed, o.seeds, ctx.threads,
                     [&](int done, int total, const eval::RunRecord& last) {
                       successes += last.result.success ? 1 : 0;
                       progress.Update(done, total, successes);
                     });
  progress.Finish();
  const double wall_s = progress.Elapsed();
  const eval::Summary summary = eval::Summarize(runs);

  for (const eval::RunRecord& r : runs) {
    const std::string path = dir + "/trajectories/" + TrajectoryName(r.world, r.seed);
    if (absl::Status s = sim::WriteTrajectoryCsv(path, r.result.trajectory); !s.ok()) return s;
  }
  if (absl::Status s = WriteRunsCsv(dir + "/runs.csv", runs); !s.ok()) return s;
  if (pictures) {
    for (size_t w = 0; w < worlds.size(); ++w) {
      std::vector<render::WorldMapRun> drawn;
      for (int k = 0; k < o.seeds; ++k) {
        const eval::RunRecord& r = runs[w * static_cast<size_t>(o.seeds) + static_cast<size_t>(k)];
        drawn.push_back({absl::StrCat("seed ", r.seed), &r.result});
      }
      render::WorldMapOptions picture;
      picture.title = absl::StrFormat("BARN world %d: %s", worlds[w].index, policy.name);
      picture.collision_outline = config.episode.collision_outline;
      const std::string path = absl::StrFormat("%s/pictures/world_%03d.png", dir, worlds[w].index);
      if (absl::Status s = render::RenderWorldMap(path, worlds[w], drawn, picture); !s.ok()) {
        return s;
      }
    }
  }
  if (absl::Status s = WriteSummaryJson(dir + "/summary.json", policy, summary, runs, ctx, wall_s);
      !s.ok()) {
    return s;
  }
  if (!o.quiet && summary.plan_errors > 0) {
    std::fprintf(stderr, "eval %s: %d failed Plan() calls in %d runs (see summary.json)\n",
                 policy.name.c_str(), summary.plan_errors, summary.runs_with_plan_errors);
  }
  return summary;
}

int RunEval(const EvalOptions& o) {
  if (o.policies.empty()) return ReportError("eval", absl::InvalidArgumentError("no --policy"));
  EvalContext ctx;
  ctx.options = &o;
  ctx.command_line = CommandLine();
  ctx.worlds_dir = o.worlds.empty() ? DefaultWorldsDir() : o.worlds;
  ctx.walls = o.walls.empty() ? sim::WallsOfWorldsDir(ctx.worlds_dir) : o.walls;
  ctx.threads = o.threads > 0 ? o.threads
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  absl::StatusOr<planning::PlannerConfig> planner_config =
      proto_convert::LoadPlannerConfig(o.config, planning::PlannerConfig{});
  if (!planner_config.ok()) return ReportError("eval", planner_config.status());
  eval::ClosedLoopConfig config;
  config.global_path = !o.no_global_path;
  config.max_speed = o.max_speed;
  if (absl::Status s = proto_convert::ApplySimModel(o.sim_model, &config.episode); !s.ok()) {
    return ReportError("eval", s);
  }
  absl::StatusOr<navigation::NavigatorConfig> navigator =
      proto_convert::LoadNavigationConfig(o.navigation_config, config.navigator);
  if (!navigator.ok()) return ReportError("eval", navigator.status());
  config.navigator = *navigator;
  if (absl::Status s = ApplyLinkOptions(o.link, config.episode.control_period, &config.link);
      !s.ok()) {
    return ReportError("eval", s);
  }
  for (const absl::Status& s : {config.episode.Validate(), config.navigator.Validate()}) {
    if (!s.ok()) return ReportError("eval", s);
  }

  absl::StatusOr<std::map<int, std::string>> available = ListWorlds(ctx.worlds_dir);
  if (!available.ok()) return ReportError("eval", available.status());
  if (o.world_list.empty()) {
    for (const auto& [index, path] : *available) ctx.world_indices.push_back(index);
  } else {
    absl::StatusOr<std::vector<int>> picked =
        ParseWorldList(o.world_list, *available, ctx.worlds_dir);
    if (!picked.ok()) return ReportError("eval", picked.status());
    ctx.world_indices = *picked;
  }
  std::vector<sim::BarnWorld> worlds;
  for (int index : ctx.world_indices) {
    absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(available->at(index), ctx.walls);
    if (!world.ok()) return ReportError("eval", world.status());
    worlds.push_back(std::move(*world));
  }

  std::vector<EvalPolicy> policies;
  std::set<std::string> names;
  for (const std::string& spec : o.policies) {
    absl::StatusOr<EvalPolicy> policy = MakePolicy(spec, *planner_config, o.safety);
    if (!policy.ok()) return ReportError("eval", policy.status());
    if (!names.insert(policy->name).second) {
      return ReportError("eval", absl::InvalidArgumentError(
                                     absl::StrCat("two policies are both named '", policy->name,
                                                  "' (they would share one output folder)")));
    }
    policies.push_back(std::move(*policy));
  }
  const bool pictures = o.pictures || (!o.no_pictures && worlds.size() <= kAutoPictureWorlds);

  std::vector<eval::Summary> summaries;
  for (const EvalPolicy& policy : policies) {
    absl::StatusOr<eval::Summary> s = EvaluatePolicy(policy, worlds, config, pictures, ctx);
    if (!s.ok()) return ReportError("eval", s.status());
    summaries.push_back(*s);
  }

  std::printf("%zu worlds x %d seeds (from %llu); results in %s\n", worlds.size(), o.seeds,
              static_cast<unsigned long long>(o.first_seed), o.out.c_str());
  PrintResultsTable(policies, summaries);
  return 0;
}

}  // namespace

void RegisterEval(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd = app->add_subcommand(
      "eval",
      "Drive planners through BARN worlds in the simulator (closed loop: simulated LiDAR and\n"
      "odometry -> rolling map and global path -> planner -> robot) under the BARN protocol\n"
      "(success within 1 m of the goal without contact in under 100 s; score OT / clip(T)).\n"
      "Writes OUT/<policy>/runs.csv, summary.json, trajectories/world_NNN_seed_S.csv\n"
      "(t,x,y,yaw) and pictures/world_NNN.png, and prints a table of the results.");
  cmd->add_option("--policy,-p", options->policies,
                  "Planner(s): a model file (e.g. models/hlsd-1.0.model) or 'dwa'")
      ->required();
  cmd->add_flag("--safety", options->safety,
                "Turn on the HLSD safety layer (check + recovery), whatever --config says");
  cmd->add_option("--config", options->config,
                  "Planner settings for every policy (text-proto, see config/planner.textproto; "
                  "default: built-in)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--navigation-config", options->navigation_config,
                  "Navigation settings: map, global path, goal tolerance, progress (text-proto, "
                  "see config/navigation.textproto; default: built-in)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--worlds", options->worlds,
                  "Folder of world_NNN.txt files (default: $MIRAGE_BARN_DIR/worlds, else the "
                  "repository's data/barn/worlds)");
  cmd->add_option("--walls", options->walls,
                  "Containment walls file (default: WORLDS/../containment_walls.txt)");
  cmd->add_option("--world-list", options->world_list,
                  "World indices to run, e.g. 1,2,4-10 (a range takes the worlds the folder holds; "
                  "default: every world in the folder)");
  cmd->add_option("--seeds", options->seeds, "Runs per world (seeds FIRST .. FIRST + N - 1)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--first-seed", options->first_seed, "First seed (LiDAR noise)")
      ->capture_default_str();
  cmd->add_option("--threads", options->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--out,-o", options->out, "Output folder (one subfolder per policy)")->required();
  cmd->add_flag("--no-global-path", options->no_global_path,
                "Send the goal only, not the navigator's global path");
  proto_convert::AddSimModelOptions(cmd, &options->sim_model);
  cmd->add_option("--max-speed", options->max_speed,
                  "Speed cap sent with every request, m/s (0: the planner's own)")
      ->check(CLI::Range(0.0, 10.0));
  CLI::Option* pictures =
      cmd->add_flag("--pictures", options->pictures,
                    "Draw pictures/world_NNN.png (default: when at most 20 worlds)");
  cmd->add_flag("--no-pictures", options->no_pictures, "Draw no pictures")->excludes(pictures);
  cmd->add_flag("--quiet,-q", options->quiet, "No progress on stderr");
  AddLinkOptions(cmd, &options->link);
  cmd->callback([options, exit_code] { *exit_code = RunEval(*options); });
}

}  // namespace mirage::client
