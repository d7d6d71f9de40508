#include "core/nn/training_step.h"

namespace mirage::nn {

TrainingStep::TrainingStep(Mlp* mlp, int threads)
    : mlp_(mlp), team_(threads), workers_(threads, Worker(*mlp)), adam_(*mlp) {}

void TrainingStep::Range(Eigen::Index n, int t, Eigen::Index* first, Eigen::Index* count) const {
  const auto parts = static_cast<Eigen::Index>(workers_.size());
  *first = n * t / parts;
  *count = n * (t + 1) / parts - *first;
}

double TrainingStep::Step(const Eigen::Ref<const Eigen::MatrixXf>& x,
                          const Eigen::Ref<const Eigen::MatrixXf>& target, double lr) {
  const auto elements = static_cast<double>(target.size());
  team_.Run([&](int t) {
    Worker& w = workers_[t];
    Eigen::Index first, count;
    Range(x.cols(), t, &first, &count);
    w.grads.SetZero();
    w.squared_error = 0.0;
    if (count == 0) return;
    const auto xs = x.middleCols(first, count);
    const auto ts = target.middleCols(first, count);
    const Eigen::MatrixXf& y = w.backprop.Forward(*mlp_, xs);
    // Each part's gradient is scaled by the whole batch's size, so their sum is the batch's.
    w.squared_error = MeanSquaredError(y, ts, &w.dy, elements) * static_cast<double>(y.size());
    w.backprop.Backward(*mlp_, xs, &w.dy, &w.grads);
  });
  double sse = 0.0;
  for (size_t t = 0; t < workers_.size(); ++t) {
    sse += workers_[t].squared_error;
    if (t > 0) workers_[0].grads.Add(workers_[t].grads);
  }
  adam_.Step(workers_[0].grads, lr, mlp_);
  return sse / elements;
}

double TrainingStep::SquaredError(const Eigen::Ref<const Eigen::MatrixXf>& x,
                                  const Eigen::Ref<const Eigen::MatrixXf>& target) {
  team_.Run([&](int t) {
    Worker& w = workers_[t];
    Eigen::Index first, count;
    Range(x.cols(), t, &first, &count);
    w.squared_error = 0.0;
    if (count == 0) return;
    const Eigen::MatrixXf& y = w.backprop.Forward(*mlp_, x.middleCols(first, count));
    w.squared_error = (y - target.middleCols(first, count)).squaredNorm();
  });
  double sse = 0.0;
  for (const Worker& w : workers_) sse += w.squared_error;
  return sse;
}

}  // namespace mirage::nn
