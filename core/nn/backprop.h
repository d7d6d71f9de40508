#ifndef MIRAGE_CORE_NN_BACKPROP_H_
#define MIRAGE_CORE_NN_BACKPROP_H_

#include <Eigen/Core>
#include <vector>

#include "core/nn/mlp.h"

namespace mirage::nn {

// Gradients of a loss with respect to every weight and bias of an Mlp (same shapes).
struct MlpGradients {
  std::vector<Eigen::MatrixXf> weights;
  std::vector<Eigen::VectorXf> biases;

  // Zero gradients shaped like 'mlp'.
  explicit MlpGradients(const Mlp& mlp);
  void SetZero();
  // this += other (element-wise; shapes must match).
  void Add(const MlpGradients& other);
};

// Forward pass that keeps every layer's activation, and the backward pass that uses them.
// Holds its buffers; reuse one instance per thread and batch size to avoid allocation.
class Backprop {
 public:
  // Runs the network on x (inputs x n) and keeps the activations; returns the output.
  const Eigen::MatrixXf& Forward(const Mlp& mlp, const Eigen::Ref<const Eigen::MatrixXf>& x);

  // Given dL/dy for the last Forward's output (outputs x n), ADDS dL/dW and dL/db to 'grads'.
  // Overwrites 'dy'.
  void Backward(const Mlp& mlp, const Eigen::Ref<const Eigen::MatrixXf>& x, Eigen::MatrixXf* dy,
                MlpGradients* grads);

 private:
  std::vector<Eigen::MatrixXf> activations_;  // a_l for every layer l
  Eigen::MatrixXf delta_;
};

// Mean squared error over every element of 'y' against 'target' (both outputs x n), and its
// gradient dL/dy = 2 (y - target) / size into 'dy' (as PyTorch's MSELoss with mean reduction).
double MeanSquaredError(const Eigen::Ref<const Eigen::MatrixXf>& y,
                        const Eigen::Ref<const Eigen::MatrixXf>& target, Eigen::MatrixXf* dy,
                        double scale_size = 0.0);

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_BACKPROP_H_
