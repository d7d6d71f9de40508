#include <cmath>
#include <cstdio>
#include <memory>

#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "core/common/atomic_file.h"
#include "core/data/container_file.h"
#include "core/data/run_file.h"
#include "core/data/sample_file.h"
#include "proto/convert/model_file.h"

namespace mirage::client {
namespace {

void PrintRun(const std::string& path, const data::RecordedRun& run) {
  std::printf("%s: recorded run, data set %s, seed %llu, %zu records at %.1f Hz (%.1f s)\n",
              path.c_str(), run.dataset.c_str(), static_cast<unsigned long long>(run.seed),
              run.records.size(), run.rate_hz, run.records.empty() ? 0.0 : run.records.back().t);
  double v_min = INFINITY, v_max = -INFINITY, w_abs = 0.0;
  for (const data::RunRecord& r : run.records) {
    v_min = std::min(v_min, r.command.v);
    v_max = std::max(v_max, r.command.v);
    w_abs = std::max(w_abs, std::abs(r.command.w));
  }
  std::printf("  command v in [%.3f, %.3f] m/s, |w| <= %.3f rad/s\n", v_min, v_max, w_abs);
  std::printf("  provenance: %s\n", run.provenance.c_str());
}

void PrintSamples(const std::string& path, const data::SampleSet& set) {
  size_t flipped = 0;
  double mean_range = 0.0;
  for (uint8_t f : set.flipped) flipped += f;
  for (float r : set.ranges) mean_range += r;
  mean_range /= static_cast<double>(std::max<size_t>(1, set.ranges.size()));
  std::printf("%s: training samples, technique %s, %zu samples (%zu flipped)\n", path.c_str(),
              data::TechniqueName(set.technique), set.size(), flipped);
  std::printf("  lidar %d beams from %.5f rad step %.6f rad, clip %.2f m; mean range %.3f m\n",
              set.lidar.beams, set.lidar.angle_min, set.lidar.angle_increment, set.lidar.range_max,
              mean_range);
  std::printf("  provenance: %s\n", set.provenance.c_str());
}

void PrintModel(const std::string& path, const nn::Model& m) {
  const nn::Architecture& a = m.mlp.architecture();
  std::string layers = std::to_string(a.inputs);
  for (const nn::LayerSpec& l : a.layers) {
    layers += " -> " + std::to_string(l.units) + " " + nn::ActivationName(l.activation);
  }
  const nn::Provenance& p = m.provenance;
  std::printf("%s: model '%s', %zu parameters: %s\n", path.c_str(), m.name.c_str(),
              a.ParameterCount(), layers.c_str());
  std::printf("  inputs: %d beams from %.5f rad step %.6f rad, clip %.2f m, goal, %s\n",
              m.encoding.lidar.beams, m.encoding.lidar.angle_min, m.encoding.lidar.angle_increment,
              m.encoding.lidar.range_max, m.encoding.use_velocity ? "velocity" : "no velocity");
  std::printf(
      "  trained: %s on %s, seed %llu, best epoch %d of %d, train %.5f, val %.5f, "
      "%.1f s, %d threads, Mirage %s\n",
      data::TechniqueName(p.technique), p.dataset.c_str(), static_cast<unsigned long long>(p.seed),
      p.best_epoch, p.epochs, p.train_loss, p.val_loss, p.train_seconds, p.threads,
      p.code_version.c_str());
}

int RunInspect(const std::string& path) {
  absl::StatusOr<std::string> bytes = common::ReadFile(path);
  if (!bytes.ok()) return ReportError("inspect", bytes.status());
  absl::StatusOr<data::FileKind> kind = data::DetectContainerKind(path, *bytes);
  if (!kind.ok()) return ReportError("inspect", kind.status());
  if (*kind == data::FileKind::kModel) {
    absl::StatusOr<nn::Model> model = proto_convert::ReadModelFile(path);
    if (!model.ok()) return ReportError("inspect", model.status());
    PrintModel(path, *model);
  } else if (*kind == data::FileKind::kRecordedRun) {
    absl::StatusOr<data::RecordedRun> run = data::ReadRunFile(path);
    if (!run.ok()) return ReportError("inspect", run.status());
    PrintRun(path, *run);
  } else {
    absl::StatusOr<data::SampleSet> set = data::ReadSampleFile(path);
    if (!set.ok()) return ReportError("inspect", set.status());
    PrintSamples(path, *set);
  }
  return 0;
}

}  // namespace

void RegisterInspect(CLI::App* app, int* exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app->add_subcommand(
      "inspect",
      "Check a Mirage file (run, samples or model) end to end - header, checksum, structure,\n"
      "values - and print what it holds. Exits 1 with the reason when the file is damaged.");
  cmd->add_option("file", *path, "Data file to check")->required();
  cmd->callback([path, exit_code] { *exit_code = RunInspect(*path); });
}

}  // namespace mirage::client
