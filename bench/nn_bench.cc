// The default planner network (722 -> 256 -> 256 -> 2, leaky ReLU): single-scan inference on
// one core, and training steps (forward, MSE, backward, Adam) in samples per second on two
// threads - the figure bench/train_throughput.sh compares with PyTorch.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/common/rng.h"
#include "core/nn/model.h"
#include "core/nn/training_step.h"

namespace mirage::bench {
namespace {

nn::Model DefaultModel() {
  nn::Model m;
  m.name = "bench";
  m.mlp = nn::Mlp(nn::Architecture{});
  m.mlp.Initialize(1);
  const int n = m.encoding.size();
  m.input_mean = Eigen::VectorXf::Constant(n, 1.0f);
  m.input_std = Eigen::VectorXf::Constant(n, 0.5f);
  m.output_mean = Eigen::VectorXf::Zero(2);
  m.output_std = Eigen::VectorXf::Ones(2);
  return m;
}

// One scan through the Predictor as a planner calls it: encode, normalise, forward, de-normalise.
void BM_InferenceSingleScan(benchmark::State& state) {
  const nn::Model model = DefaultModel();
  nn::Predictor predictor(model);
  common::Rng rng(2);
  std::vector<float> ranges(720);
  for (float& r : ranges) r = static_cast<float>(rng.Uniform(0.2, 2.5));
  for (auto _ : state) {
    benchmark::DoNotOptimize(predictor.Predict(ranges.data(), {0.8, 0.6}, {0.4, 0.1}));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_InferenceSingleScan);

// Forward pass of a batch (samples/s), one core.
void BM_InferenceBatch(benchmark::State& state) {
  const nn::Model model = DefaultModel();
  const auto n = static_cast<Eigen::Index>(state.range(0));
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(722, n), y;
  std::vector<Eigen::MatrixXf> scratch;
  for (auto _ : state) {
    model.mlp.Forward(x, &y, &scratch);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_InferenceBatch)->Arg(1024);

// One Adam training step on a ready batch with two threads; items are samples.
void BM_TrainStep(benchmark::State& state) {
  nn::Mlp mlp(nn::Architecture{});
  mlp.Initialize(3);
  const auto batch = static_cast<Eigen::Index>(state.range(0));
  nn::TrainingStep step(&mlp, static_cast<int>(state.range(1)));
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(722, batch);
  const Eigen::MatrixXf t = Eigen::MatrixXf::Random(2, batch);
  for (auto _ : state) benchmark::DoNotOptimize(step.Step(x, t, 3e-4));
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_TrainStep)
    ->Args({32, 2})
    ->Args({256, 2})
    ->Args({32, 1})
    ->Args({256, 1})
    ->UseRealTime();

}  // namespace
}  // namespace mirage::bench

BENCHMARK_MAIN();
