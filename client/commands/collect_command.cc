#include <cstdio>
#include <memory>

#include "absl/strings/str_format.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/progress.h"
#include "core/data/exploration.h"
#include "core/data/run_file.h"

namespace mirage::client {
namespace {

struct CollectOptions {
  std::string dataset = "d0.4";
  std::string config;
  std::string out;
  uint64_t seed = 1;
  double duration_s = 0.0;
};

int RunCollect(const CollectOptions& o) {
  absl::StatusOr<proto_convert::PipelineSettings> settings = LoadSettings(o.dataset, o.config);
  if (!settings.ok()) return ReportError("collect", settings.status());
  data::ExplorationConfig config = settings->exploration;
  if (o.duration_s > 0.0) config.duration_s = o.duration_s;
  Progress progress(absl::StrFormat("collect %s (%.0f s at %.0f Hz, seed %d)", config.dataset,
                                    config.duration_s, config.rate_hz, o.seed));
  absl::StatusOr<data::RecordedRun> run = data::Explore(config, o.seed);
  if (!run.ok()) return ReportError("collect", run.status());
  if (absl::Status s = data::WriteRunFile(o.out, *run); !s.ok()) {
    return ReportError("collect", s);
  }
  progress.Finish();
  double v_sum = 0.0, path = 0.0;
  for (size_t i = 0; i < run->records.size(); ++i) {
    v_sum += run->records[i].velocity.v;
    if (i > 0) {
      path += (run->records[i].pose.Position() - run->records[i - 1].pose.Position()).Norm();
    }
  }
  std::printf("wrote %s: %zu records, %.1f s, %.1f m travelled, mean v %.3f m/s, seed %llu\n",
              o.out.c_str(), run->records.size(), run->records.back().t, path,
              v_sum / static_cast<double>(run->records.size()),
              static_cast<unsigned long long>(o.seed));
  return 0;
}

}  // namespace

void RegisterCollect(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<CollectOptions>();
  CLI::App* cmd = app->add_subcommand(
      "collect",
      "Drive the simulated robot randomly in empty space and record its motion.\n"
      "Writes a recorded-run file (poses, velocities and commands at the recording rate).\n"
      "Data sets: d0.4 (v about 0.4 m/s) and d1.0 (v in [0, 1] m/s), w in [-1.57, 1.57].");
  cmd->add_option("--dataset", options->dataset, "Exploration preset: d0.4 or d1.0")
      ->check(CLI::IsMember({"d0.4", "d1.0"}))
      ->capture_default_str();
  cmd->add_option("--config", options->config,
                  "Pipeline config (text-proto, see config/pipeline.textproto)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", options->seed, "Random seed")->capture_default_str();
  cmd->add_option("--duration", options->duration_s,
                  "Seconds to record (overrides the config; default 600)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out,-o", options->out, "Output run file")->required();
  cmd->callback([options, exit_code] { *exit_code = RunCollect(*options); });
}

}  // namespace mirage::client
