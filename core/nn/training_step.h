#ifndef MIRAGE_CORE_NN_TRAINING_STEP_H_
#define MIRAGE_CORE_NN_TRAINING_STEP_H_

#include <Eigen/Core>
#include <vector>

#include "core/nn/adam.h"
#include "core/nn/backprop.h"
#include "core/nn/mlp.h"
#include "core/nn/thread_team.h"

namespace mirage::nn {

// Data-parallel mini-batch steps on one network: the batch's columns are split evenly over the
// threads, each computes its part's gradients, and they are summed in thread order before one
// Adam update - so results repeat bit for bit for a thread count. A batch is split only so far
// that every part has kMinColumnsPerThread columns: below that, handing work to another thread
// costs more than it saves (batch 32 runs on one thread). Owns the threads and buffers.
class TrainingStep {
 public:
  TrainingStep(Mlp* mlp, int threads);

  // One Adam step with learning rate 'lr' on MSE(mlp(x), target); returns that MSE (before
  // the update). x: inputs x n, target: outputs x n.
  double Step(const Eigen::Ref<const Eigen::MatrixXf>& x,
              const Eigen::Ref<const Eigen::MatrixXf>& target, double lr);

  // Sum of squared errors of the current weights on (x, target), computed in parallel.
  double SquaredError(const Eigen::Ref<const Eigen::MatrixXf>& x,
                      const Eigen::Ref<const Eigen::MatrixXf>& target);

  int threads() const { return team_.size(); }

  static constexpr Eigen::Index kMinColumnsPerThread = 64;

 private:
  struct Worker {
    Backprop backprop;
    MlpGradients grads;
    Eigen::MatrixXf dy;
    double squared_error = 0.0;
    explicit Worker(const Mlp& mlp) : grads(mlp) {}
  };
  // How many threads share an n-column batch.
  int Parts(Eigen::Index n) const;
  // Columns [first, first + count) of an n-column batch for thread t.
  void Range(Eigen::Index n, int t, Eigen::Index* first, Eigen::Index* count) const;
  // Runs task(t) for the threads that share an n-column batch (inline when only one does).
  void ForParts(Eigen::Index n, const std::function<void(int)>& task);

  Mlp* mlp_;
  ThreadTeam team_;
  std::vector<Worker> workers_;
  Adam adam_;
};

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_TRAINING_STEP_H_
