#include <cstdio>
#include <memory>
#include <thread>

#include "absl/strings/str_format.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/progress.h"
#include "client/render/learning_curve.h"
#include "core/data/sample_file.h"
#include "core/nn/trainer.h"
#include "proto/convert/model_file.h"

namespace mirage::client {
namespace {

struct TrainOptions {
  std::string samples;
  std::string config;
  std::string out;
  std::string name;
  std::string curve;
  uint64_t seed = 1;
  int threads = 0;
};

int RunTrain(const TrainOptions& o) {
  absl::StatusOr<proto_convert::PipelineSettings> settings = LoadSettings("", o.config);
  if (!settings.ok()) return ReportError("train", settings.status());
  nn::TrainConfig config = settings->train;
  config.seed = o.seed;
  config.threads = o.threads > 0
                       ? o.threads
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  absl::StatusOr<data::SampleSet> samples = data::ReadSampleFile(o.samples);
  if (!samples.ok()) return ReportError("train", samples.status());
  const std::string name = o.name.empty() ? "model" : o.name;

  std::fprintf(stderr,
               "train %s: %zu samples (%s), batch %d, lr %g, up to %d epochs, seed %llu, "
               "%d threads\n",
               name.c_str(), samples->size(), data::TechniqueName(samples->technique),
               config.batch_size, config.learning_rate, config.max_epochs,
               static_cast<unsigned long long>(config.seed), config.threads);
  Progress progress(absl::StrFormat("train %s", name));
  absl::StatusOr<nn::TrainResult> result =
      nn::Train(*samples, config, name, [&](const nn::TrainProgress& p) {
        // Progress over the maximum number of batches (early stopping ends sooner).
        const size_t done = (p.epoch - 1) * p.batches + p.batch;
        progress.Update(done, static_cast<size_t>(p.max_epochs) * p.batches);
        if (p.epoch_done != nullptr) {
          std::fprintf(stderr, "\nepoch %3d  train %.5f  val %.5f  lr %.2g  %.1f s\n",
                       p.epoch_done->epoch, p.epoch_done->train_loss, p.epoch_done->val_loss,
                       p.epoch_done->learning_rate, p.epoch_done->seconds);
        }
      });
  if (!result.ok()) return ReportError("train", result.status());
  progress.Finish();
  if (absl::Status s = proto_convert::WriteModelFile(o.out, result->model); !s.ok()) {
    return ReportError("train", s);
  }
  const std::string curve = o.curve.empty() ? o.out + ".curve.png" : o.curve;
  render::LearningCurveOptions curve_options;
  curve_options.title = absl::StrFormat("%s: normalised MSE of (v, w)", name);
  if (absl::Status s = render::RenderLearningCurve(curve, result->history, curve_options);
      !s.ok()) {
    return ReportError("train", s);
  }
  const nn::Provenance& p = result->model.provenance;
  std::printf(
      "wrote %s: best epoch %d of %d, train loss %.5f, validation loss %.5f "
      "(normalised MSE), %lld / %lld samples, %.1f s%s\n",
      o.out.c_str(), p.best_epoch, p.epochs, p.train_loss, p.val_loss,
      static_cast<long long>(p.train_samples), static_cast<long long>(p.val_samples),
      p.train_seconds, result->history.stopped_early ? ", stopped early" : "");
  std::printf("learning curve: %s\n", curve.c_str());
  return 0;
}

}  // namespace

void RegisterTrain(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* cmd = app->add_subcommand(
      "train",
      "Train a planner network on hallucinated samples: (scan, local goal [, velocity]) ->\n"
      "(v, w). Mini-batch Adam on the MSE of standardised outputs, a held-out validation\n"
      "split, learning-rate decay and early stopping keeping the best weights. Writes the\n"
      "model file and a learning-curve picture; settings in the config's train section.");
  cmd->add_option("--samples", options->samples, "Sample file from `mirage hallucinate`")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", options->out, "Output model file")->required();
  cmd->add_option("--name", options->name, "Model name, e.g. hlsd-1.0");
  cmd->add_option("--curve", options->curve,
                  "Learning-curve picture (.png or .svg; default OUT.curve.png)");
  cmd->add_option("--config", options->config, "Pipeline config (text-proto)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", options->seed, "Random seed (initialisation, order, noise)")
      ->capture_default_str();
  cmd->add_option("--threads", options->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 64));
  cmd->callback([options, exit_code] { *exit_code = RunTrain(*options); });
}

}  // namespace mirage::client
