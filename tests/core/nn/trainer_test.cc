#include "core/nn/trainer.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/common/rng.h"
#include "tests/support/synthetic_samples.h"

namespace mirage::nn {
namespace {

TrainConfig SmallConfig() {
  TrainConfig c;
  c.hidden = {32, 32};
  c.batch_size = 32;
  c.learning_rate = 3e-3;
  c.max_epochs = 25;
  c.val_block_records = 20;
  c.range_noise_m = 0.0;
  c.threads = 2;
  return c;
}

TEST(TrainerTest, RecoversAKnownFunction) {
  const data::SampleSet samples = testing::KnownFunctionSamples(4000, 16, 1);
  absl::StatusOr<TrainResult> r = Train(samples, SmallConfig(), "known");
  ASSERT_TRUE(r.ok()) << r.status();
  const TrainingHistory& h = r->history;
  ASSERT_FALSE(h.epochs.empty());
  EXPECT_LT(h.epochs.back().train_loss, 0.2 * h.epochs.front().train_loss);
  const double best = h.epochs[h.best_epoch - 1].val_loss;
  EXPECT_LT(best, 0.02) << "normalised validation MSE";
  // The kept weights are the best epoch's: nothing in the history beats them.
  for (const EpochStats& e : h.epochs) EXPECT_GE(e.val_loss, best);
  // Predictions in physical units are close to the function on fresh inputs.
  const data::SampleSet fresh = testing::KnownFunctionSamples(200, 16, 99);
  Predictor predictor(r->model);
  double err = 0.0;
  for (size_t i = 0; i < fresh.size(); ++i) {
    const robot::Twist y =
        predictor.Predict(fresh.Scan(i), {fresh.goal[2 * i], fresh.goal[2 * i + 1]},
                          {fresh.velocity[2 * i], fresh.velocity[2 * i + 1]});
    err += std::abs(y.v - fresh.action[2 * i]) + std::abs(y.w - fresh.action[2 * i + 1]);
  }
  EXPECT_LT(err / (2.0 * static_cast<double>(fresh.size())), 0.05);
  EXPECT_TRUE(r->model.Validate().ok());
  EXPECT_EQ(r->model.provenance.best_epoch, h.best_epoch);
  EXPECT_EQ(r->model.provenance.dataset, "synthetic");
  EXPECT_GT(r->model.provenance.val_samples, 0);
}

TEST(TrainerTest, RepeatableForTheSameSeedAndThreads) {
  const data::SampleSet samples = testing::KnownFunctionSamples(1500, 8, 2);
  TrainConfig c = SmallConfig();
  c.max_epochs = 3;
  c.range_noise_m = 0.03;
  const TrainResult a = *Train(samples, c, "a");
  const TrainResult b = *Train(samples, c, "b");
  for (size_t l = 0; l < a.model.mlp.weights().size(); ++l) {
    EXPECT_EQ(a.model.mlp.weights()[l], b.model.mlp.weights()[l]) << "layer " << l;
  }
  EXPECT_EQ(a.history.epochs.back().val_loss, b.history.epochs.back().val_loss);
  c.seed = 2;
  const TrainResult other = *Train(samples, c, "c");
  EXPECT_NE(a.model.mlp.weights()[0], other.model.mlp.weights()[0]);
}

TEST(TrainerTest, ThreadCountChangesOnlyRounding) {
  const data::SampleSet samples = testing::KnownFunctionSamples(1500, 8, 3);
  TrainConfig c = SmallConfig();
  c.max_epochs = 2;
  c.threads = 1;
  const TrainResult one = *Train(samples, c, "one");
  c.threads = 2;
  const TrainResult two = *Train(samples, c, "two");
  EXPECT_NEAR(one.history.epochs.back().val_loss, two.history.epochs.back().val_loss,
              1e-3 * one.history.epochs.back().val_loss + 1e-6);
}

TEST(TrainerTest, EarlyStoppingAndLearningRateDecay) {
  // Targets are pure noise: validation never improves for long, so the learning rate drops
  // and training stops early, keeping the best epoch.
  data::SampleSet samples = testing::KnownFunctionSamples(1500, 8, 4);
  common::Rng rng(5);
  for (float& a : samples.action) a = static_cast<float>(rng.Normal());
  TrainConfig c = SmallConfig();
  c.max_epochs = 60;
  c.early_stop_patience = 4;
  c.lr_patience = 1;
  const TrainResult r = *Train(samples, c, "noise");
  EXPECT_TRUE(r.history.stopped_early);
  EXPECT_LT(r.history.epochs.size(), 60u);
  EXPECT_EQ(static_cast<int>(r.history.epochs.size()), r.history.best_epoch + 4);
  EXPECT_LT(r.history.epochs.back().learning_rate, c.learning_rate);
}

TEST(TrainerTest, RejectsBadConfigsAndTooFewSamples) {
  const data::SampleSet samples = testing::KnownFunctionSamples(100, 8, 6);
  TrainConfig c = SmallConfig();
  c.batch_size = 0;
  EXPECT_EQ(Train(samples, c, "x").status().code(), absl::StatusCode::kInvalidArgument);
  c = SmallConfig();
  c.learning_rate = -1;
  EXPECT_FALSE(Train(samples, c, "x").ok());
  c = SmallConfig();
  c.batch_size = 1000;
  absl::StatusOr<TrainResult> r = Train(samples, c, "x");
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(r.status().message()).find("too few samples"), std::string::npos);
}

TEST(TrainerTest, VelocityInputIsOptional) {
  const data::SampleSet samples = testing::KnownFunctionSamples(600, 8, 7);
  TrainConfig c = SmallConfig();
  c.max_epochs = 1;
  c.use_velocity = true;
  const TrainResult r = *Train(samples, c, "v");
  EXPECT_EQ(r.model.mlp.architecture().inputs, 8 + 2 + 2);
  c.use_velocity = false;
  EXPECT_EQ(Train(samples, c, "nv")->model.mlp.architecture().inputs, 8 + 2);
}

}  // namespace
}  // namespace mirage::nn
