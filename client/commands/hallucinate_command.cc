#include <cstdio>
#include <memory>
#include <thread>

#include "absl/strings/str_format.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/hallucinate_online.h"
#include "client/commands/progress.h"
#include "client/commands/server_options.h"
#include "core/data/run_file.h"
#include "core/data/sample_file.h"
#include "core/hallucination/sample_builder.h"

namespace mirage::client {
namespace {

struct HallucinateOptions {
  std::string run;
  std::string technique = "minimal";
  bool technique_given = false;  // -t on the command line (else a server draws both)
  std::string config;
  std::string out;
  uint64_t seed = 1;
  int threads = 0;
  bool server_given = false;  // -s/--server on the command line: ask that server instead
  // With a server: its address and TLS, --record, --scans and --timeout (the rest comes from
  // the fields above).
  HallucinateOnlineOptions online;
};

// Hallucinates the run in-process and writes the sample file.
int RunHallucinateOffline(const HallucinateOptions& o) {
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

// With a server, what it hallucinates at --record, drawn; else the sample file, built here.
int RunHallucinate(const HallucinateOptions& o) {
  if (!o.server_given) return RunHallucinateOffline(o);
  HallucinateOnlineOptions online = o.online;
  online.run = o.run;
  online.out = o.out;
  online.seed = o.seed;
  online.technique = o.technique_given ? o.technique : "both";
  return RunHallucinateOnline(online);
}

}  // namespace

void RegisterHallucinate(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<HallucinateOptions>();
  CLI::App* cmd = app->add_subcommand(
      "hallucinate",
      "Turn a recorded run into training samples by hallucinating obstacles.\n"
      "most-constrained (LfH): everything outside the plan's swept footprint is obstacle.\n"
      "minimal (HLSD): the representative minimal set, with augmented scans sampled between\n"
      "per-beam min and max ranges. Each sample: (scan, local goal, velocity) -> (v, w).\n"
      "With -s/--server HOST:PORT, asks a mirage-server (mirage.v1.Planner/Hallucinate)\n"
      "for the configuration at --record, sending the run's poses and velocities from there\n"
      "on, and draws its answer to --out (.png or .svg) as `mirage render` does: both\n"
      "techniques side by side unless --technique picks one, the minimal one with its min/max\n"
      "envelopes and --scans sampled scans.");
  AddServerOptions(cmd, &options->online.server);
  CLI::Option* server = cmd->get_option("--server")->each([options](const std::string&) {
    options->server_given = true;
  });
  cmd->add_option("--run", options->run, "Recorded-run file from `mirage collect`")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--technique,-t", options->technique,
                  "most-constrained (lfh) or minimal (hlsd); with --server also both (its default)")
      ->capture_default_str()
      ->each([options](const std::string&) { options->technique_given = true; });
  cmd->add_option("--config", options->config, "Pipeline config (text-proto)")
      ->check(CLI::ExistingFile)
      ->excludes(server);
  cmd->add_option("--record", options->online.record,
                  "With --server: record index of the configuration to draw")
      ->capture_default_str()
      ->needs(server);
  cmd->add_option("--scans", options->online.scans,
                  "With --server: sampled scans to ask for and draw (minimal technique)")
      ->check(CLI::Range(0, 8))
      ->capture_default_str()
      ->needs(server);
  cmd->add_option("--timeout", options->online.timeout_s, "With --server: deadline, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->needs(server);
  cmd->add_option("--seed", options->seed, "Random seed of the augmentation")
      ->capture_default_str();
  cmd->add_option("--threads", options->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 64))
      ->excludes(server);
  cmd->add_option("--out,-o", options->out,
                  "Output sample file; with --server the picture (.png or .svg)")
      ->required();
  cmd->callback([options, exit_code] { *exit_code = RunHallucinate(*options); });
}

}  // namespace mirage::client
