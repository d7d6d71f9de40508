#include "core/nn/training_step.h"

#include <algorithm>

namespace mirage::nn {

TrainingStep::TrainingStep(Mlp* mlp, int threads)
    : mlp_(mlp), team_(threads), workers_(threads, Worker(*mlp)), adam_(*mlp) {}

int TrainingStep::Parts(Eigen::Index n) const {
  const Eigen::Index by_size = std::max<Eigen::Index>(1, n / kMinColumnsPerThread);
  return static_cast<int>(
      std::min<Eigen::Index>(by_size, static_cast<Eigen::Index>(workers_.size())));
}

void TrainingStep::Range(Eigen::Index n, int t, Eigen::Index* first, Eigen::Index* count) const {
  const Eigen::Index parts = Parts(n);
  if (t >= parts) {
    *first = n;
    *count = 0;
    return;
  }
  *first = n * t / parts;
  *count = n * (t + 1) / parts - *first;
}

void TrainingStep::ForParts(Eigen::Index n, const std::function<void(int)>& task) {
  if (Parts(n) == 1) {
    task(0);  // the other threads' parts are empty and not summed
  } else {
    team_.Run(task);
  }
}

double TrainingStep::Step(const Eigen::Ref<const Eigen::MatrixXf>& x,
                          const Eigen::Ref<const Eigen::MatrixXf>& target, double lr) {
  const auto elements = static_cast<double>(target.size());
  ForParts(x.cols(), [&](int t) {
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
  const int parts = Parts(x.cols());
  for (int t = 0; t < parts; ++t) {
    sse += workers_[t].squared_error;
    if (t > 0) workers_[0].grads.Add(workers_[t].grads);
  }
  adam_.Step(workers_[0].grads, lr, mlp_);
  return sse / elements;
}

double TrainingStep::SquaredError(const Eigen::Ref<const Eigen::MatrixXf>& x,
                                  const Eigen::Ref<const Eigen::MatrixXf>& target) {
  ForParts(x.cols(), [&](int t) {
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
