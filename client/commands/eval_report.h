#ifndef MIRAGE_CLIENT_COMMANDS_EVAL_REPORT_H_
#define MIRAGE_CLIENT_COMMANDS_EVAL_REPORT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/commands/link_options.h"
#include "core/eval/evaluation.h"
#include "core/planning/planner.h"
#include "proto/convert/sim_model.h"

namespace mirage::client {

// `mirage eval`'s options, as given on the command line.
struct EvalOptions {
  std::vector<std::string> policies;
  bool safety = false;
  std::string config;             // planner config file (empty: built-in defaults)
  std::string navigation_config;  // navigation config file (empty: built-in defaults)
  std::string worlds;
  std::string walls;
  std::string world_list;
  int seeds = 1;
  uint64_t first_seed = 1;
  int threads = 0;
  std::string out;
  bool no_global_path = false;
  double max_speed = 0.0;
  proto_convert::SimModelOptions sim_model;  // --sim, --outline, --physics-config
  LinkOptions link;                          // --link-*: a simulated link to the planner
  bool pictures = false;                     // always draw pictures
  bool no_pictures = false;  // never (neither: when at most kAutoPictureWorlds worlds)
  bool quiet = false;
};

// A planner under evaluation, with the names it is reported under.
struct EvalPolicy {
  std::string spec;  // as given: a model file or "dwa"
  std::string name;  // the output folder and table row, e.g. "hlsd-1.0" or "hlsd-1.0-safety"
  std::unique_ptr<planning::Planner> planner;
};

// The options resolved for one `mirage eval` run: what summary.json records beside results.
struct EvalContext {
  const EvalOptions* options;
  std::string command_line;
  std::string worlds_dir;
  std::string walls;
  std::vector<int> world_indices;
  int threads = 1;
};

// "world_NNN_seed_S.csv": the file name of one run's trajectory.
std::string TrajectoryName(int world, uint64_t seed);

// OUT/<policy>/runs.csv: a header and one row per run (outcome, BARN time and scores, path
// length, Plan() errors, cycles per mode, compute times in microseconds, navigator counts).
absl::Status WriteRunsCsv(const std::string& path, const std::vector<eval::RunRecord>& runs);

// OUT/<policy>/summary.json: the policy, the run's settings, the summary's rates and means, the
// first Plan() error of 'runs', the command line, the version and the wall time 'wall_s' (s).
absl::Status WriteSummaryJson(const std::string& path, const EvalPolicy& policy,
                              const eval::Summary& s, const std::vector<eval::RunRecord>& runs,
                              const EvalContext& ctx, double wall_s);

// The results table on stdout: one row per policy ('summaries[k]' is 'policies[k]''s).
void PrintResultsTable(const std::vector<EvalPolicy>& policies,
                       const std::vector<eval::Summary>& summaries);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_EVAL_REPORT_H_
