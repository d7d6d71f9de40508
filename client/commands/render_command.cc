// `mirage render`: pictures from files. Two modes: --run draws one recorded sample's
// hallucination; --trajectory draws a run on its BARN world (e.g. mirage-bridge's --trajectory
// file), as the bridge itself once did.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/render/scene_renderer.h"
#include "client/render/world_map.h"
#include "core/common/rng.h"
#include "core/data/run_file.h"
#include "core/eval/trajectory_replay.h"
#include "core/hallucination/hallucinator.h"
#include "core/sim/barn_paths.h"
#include "core/sim/barn_world.h"
#include "proto/convert/sim_model.h"

namespace mirage::client {
namespace {

struct RenderCommandOptions {
  std::string run;
  // --trajectory mode: the run, its world and how it is drawn.
  std::string trajectory;
  std::string world;
  std::string worlds;
  std::string walls;
  std::string outline = "jackal";
  std::string physics_config;
  std::string title;
  std::string label = "run";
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

// The world file of --world (an index or a path, as the bridge resolves it); with --worlds an
// index names that folder's world_NNN.txt.
absl::StatusOr<std::string> TrajectoryWorld(const RenderCommandOptions& o) {
  absl::StatusOr<std::string> path = sim::ResolveBarnWorld(o.world);
  if (!path.ok() || o.worlds.empty() || *path == o.world) return path;
  return (std::filesystem::path(o.worlds) / std::filesystem::path(*path).filename()).string();
}

// A run as the world map draws it: the trajectory's points, and the outcome that the BARN
// rules give them (eval::ReplayTrajectory, with the outline the simulator checked).
sim::EpisodeResult JudgedRun(const sim::BarnWorld& world,
                             std::vector<sim::TrajectoryPoint> trajectory,
                             const sim::EpisodeConfig& episode) {
  eval::ReplayConfig replay;
  replay.collision_outline = episode.collision_outline;
  replay.timer_start_distance = episode.timer_start_distance;
  const eval::ReplayResult judged = eval::ReplayTrajectory(world, trajectory, replay);
  sim::EpisodeResult r;
  r.success = judged.success;
  r.collision = judged.collision;
  r.timeout = judged.timeout;
  r.time = judged.time;
  r.score = judged.score;
  r.score_4_8 = judged.score_4_8;
  r.steps = static_cast<int>(trajectory.size());
  r.trajectory = std::move(trajectory);
  return r;
}

// `mirage render --trajectory`: every input is read and checked before the picture is drawn,
// so a bad file (exit 2, named) leaves no output behind.
int RunRenderTrajectory(const RenderCommandOptions& o) {
  auto bad_input = [](const absl::Status& s) { return ReportError("render", s, 2); };
  if (o.world.empty()) {
    return bad_input(absl::InvalidArgumentError("--trajectory needs --world N|PATH"));
  }
  absl::StatusOr<std::string> world_path = TrajectoryWorld(o);
  if (!world_path.ok()) return bad_input(world_path.status());
  const std::string walls = o.walls.empty() ? sim::WallsBeside(*world_path) : o.walls;
  absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(*world_path, walls);
  if (!world.ok()) return bad_input(world.status());
  sim::EpisodeConfig episode;  // the collision outline, as the simulator sized it
  if (absl::Status s =
          proto_convert::ApplySimModel({"kinematic", o.outline, o.physics_config}, &episode);
      !s.ok()) {
    return bad_input(s);
  }
  absl::StatusOr<std::vector<sim::TrajectoryPoint>> points = eval::ReadTrajectoryCsv(o.trajectory);
  if (!points.ok()) return bad_input(points.status());
  const sim::EpisodeResult run = JudgedRun(*world, *std::move(points), episode);
  render::WorldMapOptions picture;
  picture.title =
      !o.title.empty()
          ? o.title
          : absl::StrFormat("%s, %s", std::filesystem::path(*world_path).filename().string(),
                            std::filesystem::path(o.trajectory).filename().string());
  picture.collision_outline = episode.collision_outline;
  if (absl::Status s = render::RenderWorldMap(o.out, *world, {{o.label, &run}}, picture); !s.ok()) {
    return ReportError("render", s);
  }
  const char* outcome = run.success     ? "reached the goal"
                        : run.collision ? "collided"
                        : run.timeout   ? "timed out"
                                        : "unfinished";
  std::printf("wrote %s (%s: %s, %.2f s BARN time)\n", o.out.c_str(),
              std::filesystem::path(*world_path).filename().c_str(), outcome, run.time);
  return 0;
}

int RunRenderCommand(const RenderCommandOptions& o) {
  if (o.run.empty() == o.trajectory.empty()) {
    return ReportError(
        "render",
        absl::InvalidArgumentError("give --run FILE (a sample's hallucination) or "
                                   "--trajectory FILE --world N (a run on its world)"),
        2);
  }
  return o.run.empty() ? RunRenderTrajectory(o) : RunRender(o);
}

}  // namespace

void RegisterRender(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<RenderCommandOptions>();
  CLI::App* cmd = app->add_subcommand(
      "render",
      "Draw to PNG or SVG, from a file:\n"
      "  --run FILE: one sample's hallucination: the plan, its swept footprint, the\n"
      "    hallucinated obstacles and the scan; for the minimal technique also the min/max range\n"
      "    envelope and several sampled scans. Robot frame, x forward (up), with a 1 m scale.\n"
      "  --trajectory FILE --world N: a run (t,x,y,yaw, as mirage-bridge --trajectory and\n"
      "    mirage eval write it) on its BARN world, coloured by the outcome the BARN rules give.");
  CLI::Option* run =
      cmd->add_option("--run", options->run, "Recorded-run file from `mirage collect`")
          ->check(CLI::ExistingFile);
  CLI::Option* trajectory = cmd->add_option(
      "--trajectory", options->trajectory,
      "A run's trajectory CSV (header t,x,y,yaw), e.g. from mirage-bridge --trajectory");
  run->excludes(trajectory);
  cmd->add_option("--sample", options->sample, "--run: record index of the sample to draw")
      ->capture_default_str()
      ->excludes(trajectory);
  cmd->add_option("--technique,-t", options->technique,
                  "--run: most-constrained (lfh), minimal (hlsd) or both (side by side)")
      ->capture_default_str()
      ->excludes(trajectory);
  cmd->add_option("--scans", options->scans, "--run: sampled scans to draw (minimal technique)")
      ->check(CLI::Range(0, 8))
      ->capture_default_str()
      ->excludes(trajectory);
  cmd->add_option("--config", options->config, "--run: pipeline config (text-proto)")
      ->check(CLI::ExistingFile)
      ->excludes(trajectory);
  cmd->add_option("--seed", options->seed, "--run: seed of the sampled scans (as for hallucinate)")
      ->capture_default_str()
      ->excludes(trajectory);
  cmd->add_option("--world", options->world,
                  "--trajectory: the run's BARN world, a number (of data/barn, or "
                  "$MIRAGE_BARN_DIR) or a world file")
      ->needs(trajectory);
  cmd->add_option("--worlds", options->worlds,
                  "--trajectory: folder of world_NNN.txt files for a numbered --world")
      ->needs(trajectory);
  cmd->add_option("--walls", options->walls,
                  "--trajectory: containment walls (default: beside the world's folder)")
      ->needs(trajectory);
  cmd->add_option("--outline", options->outline,
                  "--trajectory: the collision outline the run was checked with: jackal, "
                  "chassis or fenders")
      ->check(CLI::IsMember({"jackal", "chassis", "fenders"}))
      ->capture_default_str()
      ->needs(trajectory);
  cmd->add_option("--physics-config", options->physics_config,
                  "--trajectory: the Jackal's physics config, whose dimensions size the outline")
      ->check(CLI::ExistingFile)
      ->needs(trajectory);
  cmd->add_option("--title", options->title,
                  "--trajectory: the picture's title (default: the world and trajectory files)")
      ->needs(trajectory);
  cmd->add_option("--label", options->label, "--trajectory: the run's name in the caption")
      ->capture_default_str()
      ->needs(trajectory);
  cmd->add_option("--out,-o", options->out, "Output picture (.png or .svg)")->required();
  cmd->callback([options, exit_code] { *exit_code = RunRenderCommand(*options); });
}

}  // namespace mirage::client
