#include "core/nn/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/common/rng.h"
#include "core/common/version.h"
#include "core/nn/training_step.h"

namespace mirage::nn {
namespace {

constexpr size_t kNoisePoolSize = size_t{1} << 20;  // N(0, sigma) values shared by all samples
constexpr size_t kValidationChunk = 2048;

// Indices of the training and validation samples.
struct Split {
  std::vector<uint32_t> train, val;
};

Split SplitByBlocks(const data::SampleSet& s, const TrainConfig& c) {
  Split split;
  const uint64_t seed = common::Rng::DeriveSeed(c.seed, 0x51);
  for (uint32_t i = 0; i < s.size(); ++i) {
    const uint64_t block = s.source[i] / static_cast<uint32_t>(c.val_block_records);
    const bool val = common::Rng(common::Rng::DeriveSeed(seed, block)).Uniform() < c.val_fraction;
    (val ? split.val : split.train).push_back(i);
  }
  return split;
}

// Per-feature mean and standard deviation over 'indices' (std floored at 1e-3).
void FitNormalisation(const data::SampleSet& s, const std::vector<uint32_t>& indices,
                      Model* model) {
  const int beams = s.lidar.beams;
  const int n_in = model->encoding.size();
  std::vector<double> sum(n_in, 0.0), sq(n_in, 0.0), out_sum(2, 0.0), out_sq(2, 0.0);
  std::vector<float> x(n_in);
  for (uint32_t j : indices) {
    const float* r = s.Scan(j);
    for (int b = 0; b < beams; ++b) x[b] = r[b];
    x[beams] = s.goal[2 * j];
    x[beams + 1] = s.goal[2 * j + 1];
    if (model->encoding.use_velocity) {
      x[beams + 2] = s.velocity[2 * j];
      x[beams + 3] = s.velocity[2 * j + 1];
    }
    for (int k = 0; k < n_in; ++k) {
      sum[k] += x[k];
      sq[k] += static_cast<double>(x[k]) * x[k];
    }
    for (int k = 0; k < 2; ++k) {
      out_sum[k] += s.action[2 * j + k];
      out_sq[k] += static_cast<double>(s.action[2 * j + k]) * s.action[2 * j + k];
    }
  }
  const auto n = static_cast<double>(indices.size());
  auto fill = [n](const std::vector<double>& a, const std::vector<double>& b, Eigen::VectorXf* mean,
                  Eigen::VectorXf* std) {
    mean->resize(static_cast<Eigen::Index>(a.size()));
    std->resize(static_cast<Eigen::Index>(a.size()));
    for (size_t k = 0; k < a.size(); ++k) {
      const double m = a[k] / n;
      const double var = std::max(0.0, b[k] / n - m * m);
      (*mean)(k) = static_cast<float>(m);
      (*std)(k) = static_cast<float>(std::max(std::sqrt(var), 1e-3));
    }
  };
  fill(sum, sq, &model->input_mean, &model->input_std);
  fill(out_sum, out_sq, &model->output_mean, &model->output_std);
}

// One sample as a normalised input column (with range noise when 'noise' is given) and target.
void EncodeSample(const data::SampleSet& s, uint32_t j, const Model& model, const float* noise,
                  float* ranges_scratch, float* x, float* t) {
  const float* r = s.Scan(j);
  if (noise != nullptr) {
    for (int b = 0; b < s.lidar.beams; ++b) ranges_scratch[b] = r[b] + noise[b];
    r = ranges_scratch;
  }
  EncodeInput(model, r, {s.goal[2 * j], s.goal[2 * j + 1]},
              {s.velocity[2 * j], s.velocity[2 * j + 1]}, x);
  for (int k = 0; k < 2; ++k) {
    t[k] = (s.action[2 * j + k] - model.output_mean(k)) / model.output_std(k);
  }
}

std::string DatasetOf(const std::string& provenance) {
  const size_t at = provenance.find("dataset=");
  if (at == std::string::npos) return "";
  const size_t from = at + 8;
  return provenance.substr(from, provenance.find(' ', from) - from);
}

// The network for 'samples' (inputs from the LiDAR layout, the goal and optionally the
// velocity; config.hidden leaky-ReLU layers; two outputs), initialised, with the input and
// output normalisation fitted on the training split.
void InitModel(const data::SampleSet& samples, const TrainConfig& config, const std::string& name,
               const Split& split, Model* model) {
  model->name = name;
  model->encoding.lidar = samples.lidar;
  model->encoding.use_velocity = config.use_velocity;
  Architecture arch;
  arch.inputs = model->encoding.size();
  arch.leaky_slope = config.leaky_slope;
  arch.layers.clear();
  for (int h : config.hidden) arch.layers.push_back({h, Activation::kLeakyRelu});
  arch.layers.push_back({2, Activation::kIdentity});
  model->mlp = Mlp(arch);
  model->mlp.Initialize(common::Rng::DeriveSeed(config.seed, 0x1417));
  FitNormalisation(samples, split.train, model);
}

// Range noise: one pool of N(0, sigma) values; each sample reads a random window of it.
std::vector<float> NoisePool(const TrainConfig& config) {
  std::vector<float> noise_pool(kNoisePoolSize);
  common::Rng rng(common::Rng::DeriveSeed(config.seed, 0x2017));
  for (float& v : noise_pool) v = static_cast<float>(config.range_noise_m * rng.Normal());
  return noise_pool;
}

// The epochs' working state and their two passes: one epoch of mini-batch steps over the
// shuffled training split, and the validation loss.
class EpochRunner {
 public:
  EpochRunner(const data::SampleSet& samples, const TrainConfig& config, const Split& split,
              Model* model)
      : samples_(samples),
        config_(config),
        split_(split),
        model_(*model),
        step_(&model->mlp, config.threads),
        noise_pool_(NoisePool(config)),
        noisy_(config.range_noise_m > 0.0),
        beams_(samples.lidar.beams),
        n_in_(model->encoding.size()),
        noisy_ranges_(beams_),
        order_(split.train),
        batches_(order_.size() / config.batch_size) {}  // the remainder is dropped

  size_t batches() const { return batches_; }

  // One pass of Adam steps at 'lr' over the training split, reshuffled; the mean batch loss.
  double TrainEpoch(int epoch, double lr, const TrainProgressFn& progress) {
    common::Rng shuffle(common::Rng::DeriveSeed(config_.seed, 1000 + epoch));
    for (size_t i = order_.size(); i > 1; --i) {
      std::swap(order_[i - 1], order_[static_cast<size_t>(shuffle.UniformInt(0, i - 1))]);
    }
    double loss_sum = 0.0;
    const uint64_t noise_seed = common::Rng::DeriveSeed(config_.seed, 5000 + epoch);
    x_.resize(n_in_, config_.batch_size);
    target_.resize(2, config_.batch_size);
    for (size_t b = 0; b < batches_; ++b) {
      for (int k = 0; k < config_.batch_size; ++k) {
        const uint32_t j = order_[b * config_.batch_size + k];
        const float* noise = nullptr;
        if (noisy_) {
          common::Rng pick(common::Rng::DeriveSeed(noise_seed, j));
          noise = noise_pool_.data() + pick.UniformInt(0, kNoisePoolSize - beams_);
        }
        EncodeSample(samples_, j, model_, noise, noisy_ranges_.data(), x_.col(k).data(),
                     target_.col(k).data());
      }
      loss_sum += step_.Step(x_, target_, lr);
      if (progress && (b % 64 == 0)) progress({epoch, config_.max_epochs, b, batches_, nullptr});
    }
    return loss_sum / static_cast<double>(std::max<size_t>(batches_, 1));
  }

  // Validation loss (normalised MSE) of the current weights.
  double Validate() {
    double sse = 0.0;
    for (size_t from = 0; from < split_.val.size(); from += kValidationChunk) {
      const size_t count = std::min(kValidationChunk, split_.val.size() - from);
      x_.resize(n_in_, static_cast<Eigen::Index>(count));
      target_.resize(2, static_cast<Eigen::Index>(count));
      for (size_t k = 0; k < count; ++k) {
        EncodeSample(samples_, split_.val[from + k], model_, nullptr, nullptr,
                     x_.col(static_cast<Eigen::Index>(k)).data(),
                     target_.col(static_cast<Eigen::Index>(k)).data());
      }
      sse += step_.SquaredError(x_, target_);
    }
    return sse / (2.0 * static_cast<double>(split_.val.size()));
  }

 private:
  const data::SampleSet& samples_;
  const TrainConfig& config_;
  const Split& split_;
  const Model& model_;
  TrainingStep step_;
  std::vector<float> noise_pool_;
  bool noisy_;
  int beams_;
  int n_in_;
  std::vector<float> noisy_ranges_;
  std::vector<uint32_t> order_;
  size_t batches_;
  Eigen::MatrixXf x_, target_;
};

// Keeping the best weights, learning-rate decay on a plateau, and early stopping.
class Schedule {
 public:
  explicit Schedule(const TrainConfig& config) : config_(config), lr_(config.learning_rate) {}
  double lr() const { return lr_; }

  // After an epoch: true when its weights are the best so far (keep them); sets *stop when
  // training should end.
  bool Update(double val_loss, bool* stop) {
    *stop = false;
    if (val_loss < best_val_ * (1.0 - 1e-4)) {
      best_val_ = val_loss;
      since_best_ = 0;
      since_lr_change_ = 0;
      return true;
    }
    ++since_best_;
    ++since_lr_change_;
    if (since_best_ >= config_.early_stop_patience) {
      *stop = true;
      return false;
    }
    if (since_lr_change_ >= config_.lr_patience && lr_ > config_.min_learning_rate) {
      lr_ = std::max(config_.min_learning_rate, lr_ * config_.lr_decay);
      since_lr_change_ = 0;
    }
    return false;
  }

 private:
  const TrainConfig& config_;
  double best_val_ = std::numeric_limits<double>::infinity();
  double lr_;
  int since_best_ = 0, since_lr_change_ = 0;
};

// What the model file records of its training: the data, the settings and the kept epoch.
void FillProvenance(const data::SampleSet& samples, const TrainConfig& config, const Split& split,
                    const TrainingHistory& history, double train_seconds, Model* model) {
  const EpochStats& kept = history.epochs[history.best_epoch - 1];
  Provenance& p = model->provenance;
  p.technique = samples.technique;
  p.dataset = DatasetOf(samples.provenance);
  p.samples = samples.provenance;
  p.seed = config.seed;
  p.epochs = static_cast<int>(history.epochs.size());
  p.best_epoch = history.best_epoch;
  p.train_loss = kept.train_loss;
  p.val_loss = kept.val_loss;
  p.train_seconds = train_seconds;
  p.threads = config.threads;
  p.train_samples = static_cast<int64_t>(split.train.size());
  p.val_samples = static_cast<int64_t>(split.val.size());
  p.code_version = kMirageVersion;
}

}  // namespace

absl::Status TrainConfig::Validate() const {
  if (hidden.empty() || hidden.size() > 8) {
    return absl::InvalidArgumentError("train: 'hidden' needs 1 to 8 layers");
  }
  for (int h : hidden) {
    if (h < 1 || h > 4096) return absl::InvalidArgumentError("train: hidden units in [1, 4096]");
  }
  if (batch_size < 1 || batch_size > 65536) {
    return absl::InvalidArgumentError(
        absl::StrCat("train: batch_size in [1, 65536], got ", batch_size));
  }
  if (!(learning_rate > 0.0 && learning_rate < 1.0 && lr_decay > 0.0 && lr_decay <= 1.0 &&
        min_learning_rate > 0.0 && min_learning_rate <= learning_rate)) {
    return absl::InvalidArgumentError(
        "train: need 0 < min_learning_rate <= learning_rate < 1 and lr_decay in (0, 1]");
  }
  if (max_epochs < 1 || max_epochs > 10000 || lr_patience < 1 || early_stop_patience < 1) {
    return absl::InvalidArgumentError(
        "train: max_epochs in [1, 10000], lr_patience and early_stop_patience >= 1");
  }
  if (!(val_fraction > 0.0 && val_fraction < 1.0) || val_block_records < 1) {
    return absl::InvalidArgumentError("train: val_fraction in (0, 1), val_block_records >= 1");
  }
  if (!(range_noise_m >= 0.0 && range_noise_m < 1.0) || threads < 1 || threads > 64 ||
      !(leaky_slope >= 0.0f && leaky_slope <= 1.0f)) {
    return absl::InvalidArgumentError(
        "train: range_noise_m in [0, 1), threads in [1, 64], leaky_slope in [0, 1]");
  }
  return absl::OkStatus();
}

// Splits the samples, builds the network, then runs epochs (train, validate, schedule) until
// max_epochs or early stopping, and returns the best epoch's weights with their provenance.
absl::StatusOr<TrainResult> Train(const data::SampleSet& samples, const TrainConfig& config,
                                  const std::string& name, const TrainProgressFn& progress) {
  if (absl::Status s = config.Validate(); !s.ok()) return s;
  const Split split = SplitByBlocks(samples, config);
  if (split.train.size() < static_cast<size_t>(config.batch_size) || split.val.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("too few samples to train: ", split.train.size(),
                                                   " for training (batch ", config.batch_size,
                                                   ") and ", split.val.size(), " for validation"));
  }

  TrainResult result;
  Model& model = result.model;
  InitModel(samples, config, name, split, &model);
  EpochRunner runner(samples, config, split, &model);
  Schedule schedule(config);
  Mlp best = model.mlp;
  const auto clock_start = std::chrono::steady_clock::now();
  for (int epoch = 1; epoch <= config.max_epochs; ++epoch) {
    const auto epoch_start = std::chrono::steady_clock::now();
    EpochStats stats;
    stats.epoch = epoch;
    stats.learning_rate = schedule.lr();
    stats.train_loss = runner.TrainEpoch(epoch, stats.learning_rate, progress);
    stats.val_loss = runner.Validate();
    stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_start).count();
    result.history.epochs.push_back(stats);
    if (progress) progress({epoch, config.max_epochs, runner.batches(), runner.batches(), &stats});
    bool stop;
    if (schedule.Update(stats.val_loss, &stop)) {
      best = model.mlp;
      result.history.best_epoch = epoch;
    }
    if (stop) {
      result.history.stopped_early = epoch < config.max_epochs;
      break;
    }
  }

  model.mlp = best;
  FillProvenance(
      samples, config, split, result.history,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count(),
      &model);
  return result;
}

}  // namespace mirage::nn
