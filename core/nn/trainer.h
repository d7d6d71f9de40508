#ifndef MIRAGE_CORE_NN_TRAINER_H_
#define MIRAGE_CORE_NN_TRAINER_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/data/sample_set.h"
#include "core/nn/model.h"
#include "core/nn/training_history.h"

namespace mirage::nn {

// How to train a planner network on a sample set. The input layer's size follows from the
// samples (beams + goal [+ velocity]); 'hidden' lists the hidden layers (leaky ReLU), and the
// output layer is linear (v, w).
// Validation: whole blocks of val_block_records consecutive source records go to validation
// with probability val_fraction (so a sample's flips and augmented scans never straddle the
// split). The learning rate is multiplied by lr_decay after lr_patience epochs without a
// better validation loss (down to min_learning_rate); training stops after early_stop_patience
// such epochs or max_epochs, and the best epoch's weights are kept.
// Augmentation: Gaussian noise of range_noise_m on every training range (clipped to the range).
struct TrainConfig {
  std::vector<int> hidden = {256, 256};
  float leaky_slope = 0.01f;
  bool use_velocity = false;
  int batch_size = 256;
  double learning_rate = 3e-4;
  double lr_decay = 0.5;
  int lr_patience = 2;
  double min_learning_rate = 1e-6;
  int max_epochs = 40;
  int early_stop_patience = 5;
  double val_fraction = 0.1;
  int val_block_records = 250;
  double range_noise_m = 0.03;
  uint64_t seed = 1;
  int threads = 2;

  absl::Status Validate() const;
};

// Reported during training: after every few batches (epoch_done == nullptr) and at the end of
// every epoch (epoch_done points at its statistics).
struct TrainProgress {
  int epoch = 0;
  int max_epochs = 0;
  size_t batch = 0;
  size_t batches = 0;
  const EpochStats* epoch_done = nullptr;
};
using TrainProgressFn = std::function<void(const TrainProgress&)>;

struct TrainResult {
  Model model;
  TrainingHistory history;
};

// Trains a model named 'name' on 'samples'. Repeatable bit for bit for the same seed and
// thread count. InvalidArgument for a bad config or too few samples for both splits.
absl::StatusOr<TrainResult> Train(const data::SampleSet& samples, const TrainConfig& config,
                                  const std::string& name, const TrainProgressFn& progress = {});

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_TRAINER_H_
