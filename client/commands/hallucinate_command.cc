#include <cstdio>
#include <memory>
#include <thread>

#include "absl/strings/str_format.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/progress.h"
#include "core/data/run_file.h"
#include "core/data/sample_file.h"
#include "core/hallucination/sample_builder.h"

namespace mirage::client {
namespace {

struct HallucinateOptions {
  std::string run;
  std::string technique = "minimal";
  std::string config;
  std::string out;
  uint64_t seed = 1;
  int threads = 0;
};

int RunHallucinate(const HallucinateOptions& o) {
  absl::StatusOr<data::Technique> technique = ParseTechnique(o.technique);
  if (!technique.ok()) return ReportError("hallucinate", technique.status());
  absl::StatusOr<data::RecordedRun> run = data::ReadRunFile(o.run);
  if (!run.ok()) return ReportError("hallucinate", run.status());
  absl::StatusOr<proto_convert::PipelineSettings> settings = LoadSettings("", o.config);
  if (!settings.ok()) return ReportError("hallucinate", settings.status());
  hallucination::HallucinationConfig config = settings->hallucination;
  config.technique = *technique;
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  Progress progress(absl::StrFormat("hallucinate %s from %s (%d threads, seed %d)",
                                    data::TechniqueName(*technique), o.run, threads, o.seed));
  absl::StatusOr<data::SampleSet> set = hallucination::BuildSamples(
      *run, config, o.seed, threads,
      [&progress](size_t done, size_t total) { progress.Update(done, total); });
  if (!set.ok()) return ReportError("hallucinate", set.status());
  const double build_s = progress.ElapsedSeconds();
  if (absl::Status s = data::WriteSampleFile(o.out, *set); !s.ok()) {
    return ReportError("hallucinate", s);
  }
  progress.Finish();
  std::printf("wrote %s: %zu samples (%s, %d beams, clip %.2f m), %.0f scans/s\n", o.out.c_str(),
              set->size(), data::TechniqueName(set->technique), set->lidar.beams,
              set->lidar.range_max, static_cast<double>(set->size()) / std::max(build_s, 1e-9));
  return 0;
}

}  // namespace

void RegisterHallucinate(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<HallucinateOptions>();
  CLI::App* cmd = app->add_subcommand(
      "hallucinate",
      "Turn a recorded run into training samples by hallucinating obstacles.\n"
      "most-constrained (LfH): everything outside the plan's swept footprint is obstacle.\n"
      "minimal (HLSD): the representative minimal set, with augmented scans sampled between\n"
      "per-beam min and max ranges. Each sample: (scan, local goal, velocity) -> (v, w).");
  cmd->add_option("--run", options->run, "Recorded-run file from `mirage collect`")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--technique,-t", options->technique, "most-constrained (lfh) or minimal (hlsd)")
      ->capture_default_str();
  cmd->add_option("--config", options->config, "Pipeline config (text-proto)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", options->seed, "Random seed of the augmentation")
      ->capture_default_str();
  cmd->add_option("--threads", options->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 64));
  cmd->add_option("--out,-o", options->out, "Output sample file")->required();
  cmd->callback([options, exit_code] { *exit_code = RunHallucinate(*options); });
}

}  // namespace mirage::client
