#ifndef MIRAGE_CORE_NN_TRAINING_HISTORY_H_
#define MIRAGE_CORE_NN_TRAINING_HISTORY_H_

#include <vector>

namespace mirage::nn {

// What one training epoch did. Losses are mean squared errors on normalised outputs.
struct EpochStats {
  int epoch = 0;               // 1-based
  double train_loss = 0.0;     // mean over the epoch's mini-batches
  double val_loss = 0.0;       // on the held-out validation split after the epoch
  double learning_rate = 0.0;  // used during the epoch
  double seconds = 0.0;        // wall time of the epoch
};

// The learning curve of one training run, and which epoch's weights were kept.
struct TrainingHistory {
  std::vector<EpochStats> epochs;
  int best_epoch = 0;  // 1-based; its weights are the model's
  bool stopped_early = false;
};

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_TRAINING_HISTORY_H_
