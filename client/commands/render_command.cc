#include <cstdio>
#include <memory>

#include "absl/strings/str_format.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/render/scene_renderer.h"
#include "core/common/rng.h"
#include "core/data/run_file.h"
#include "core/hallucination/hallucinator.h"

namespace mirage::client {
namespace {

struct RenderCommandOptions {
  std::string run;
  std::string technique = "both";
  std::string config;
  std::string out;
  size_t sample = 0;
  int scans = 3;
  uint64_t seed = 1;
};

// The panel for one technique at record 'index' (which must have a full plan).
render::HallucinationPanel MakePanel(const hallucination::HallucinationConfig& config,
                                     data::Technique technique, const hallucination::Plan& plan,
                                     const data::RecordedRun& run, size_t index, int scans,
                                     uint64_t seed) {
  hallucination::HallucinationConfig c = config;
  c.technique = technique;
  hallucination::Hallucinator hallucinator(c);
  render::HallucinationPanel panel;
  panel.technique = technique;
  panel.lidar = c.lidar;
  panel.footprint = c.footprint;
  panel.plan = plan;
  panel.local_goal = hallucination::LocalGoal(plan, c.local_goal_distance_m);
  if (technique == data::Technique::kMostConstrained) {
    hallucinator.MostConstrained(plan, &panel.scan);
  } else {
    hallucinator.Minimal(plan, &panel.scan);
    // The same stream as `mirage hallucinate` uses for this record.
    common::Rng rng(common::Rng::DeriveSeed(seed, index));
    std::vector<float> sampled(static_cast<size_t>(c.lidar.beams) * scans);
    hallucinator.SampleScans(panel.scan, plan.velocity, scans, rng, sampled.data());
    for (int k = 0; k < scans; ++k) {
      panel.sampled_scans.emplace_back(sampled.begin() + k * c.lidar.beams,
                                       sampled.begin() + (k + 1) * c.lidar.beams);
    }
  }
  panel.caption = absl::StrFormat(
      "%s record %zu (t = %.2f s) | v %.2f m/s, w %.2f rad/s -> cmd (%.2f, %.2f)", run.dataset,
      index, run.records[index].t, plan.velocity.v, plan.velocity.w, plan.action.v, plan.action.w);
  return panel;
}

int RunRender(const RenderCommandOptions& o) {
  absl::StatusOr<data::RecordedRun> run = data::ReadRunFile(o.run);
  if (!run.ok()) return ReportError("render", run.status());
  absl::StatusOr<proto_convert::PipelineSettings> settings = LoadSettings("", o.config);
  if (!settings.ok()) return ReportError("render", settings.status());
  const hallucination::HallucinationConfig& config = settings->hallucination;

  std::vector<data::Technique> techniques;
  if (o.technique == "both") {
    techniques = {data::Technique::kMostConstrained, data::Technique::kMinimal};
  } else {
    absl::StatusOr<data::Technique> t = ParseTechnique(o.technique);
    if (!t.ok()) return ReportError("render", t.status());
    techniques = {*t};
  }
  if (o.sample >= run->records.size()) {
    return ReportError("render", absl::InvalidArgumentError(
                                     absl::StrFormat("--sample %zu is past the run's %zu records",
                                                     o.sample, run->records.size())));
  }
  const std::optional<hallucination::Plan> plan =
      hallucination::ExtractPlan(*run, o.sample, config.plan);
  if (!plan) {
    return ReportError("render", absl::InvalidArgumentError(absl::StrFormat(
                                     "record %zu has less than one plan horizon after it; "
                                     "pick an earlier --sample",
                                     o.sample)));
  }
  std::vector<render::HallucinationPanel> panels;
  for (data::Technique t : techniques) {
    panels.push_back(MakePanel(config, t, *plan, *run, o.sample, o.scans, o.seed));
  }
  render::RenderOptions options;
  options.title = absl::StrFormat("Hallucinated obstacles for %s, record %zu", o.run, o.sample);
  if (absl::Status s = render::RenderHallucination(o.out, panels, options); !s.ok()) {
    return ReportError("render", s);
  }
  std::printf("wrote %s (%zu panel%s)\n", o.out.c_str(), panels.size(),
              panels.size() == 1 ? "" : "s");
  return 0;
}

}  // namespace

void RegisterRender(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<RenderCommandOptions>();
  CLI::App* cmd = app->add_subcommand(
      "render",
      "Draw one sample's hallucination to PNG or SVG: the plan, its swept footprint, the\n"
      "hallucinated obstacles and the scan; for the minimal technique also the min/max range\n"
      "envelope and several sampled scans. Robot frame, x forward (up), with a 1 m scale.");
  cmd->add_option("--run", options->run, "Recorded-run file from `mirage collect`")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--sample", options->sample, "Record index of the sample to draw")
      ->capture_default_str();
  cmd->add_option("--technique,-t", options->technique,
                  "most-constrained (lfh), minimal (hlsd) or both (side by side)")
      ->capture_default_str();
  cmd->add_option("--scans", options->scans, "Sampled scans to draw (minimal technique)")
      ->check(CLI::Range(0, 8))
      ->capture_default_str();
  cmd->add_option("--config", options->config, "Pipeline config (text-proto)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", options->seed, "Seed of the sampled scans (as for hallucinate)")
      ->capture_default_str();
  cmd->add_option("--out,-o", options->out, "Output picture (.png or .svg)")->required();
  cmd->callback([options, exit_code] { *exit_code = RunRender(*options); });
}

}  // namespace mirage::client
