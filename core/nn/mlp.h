#ifndef MIRAGE_CORE_NN_MLP_H_
#define MIRAGE_CORE_NN_MLP_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "core/nn/activation.h"

namespace mirage::nn {

// One dense layer: 'units' outputs, then the activation.
struct LayerSpec {
  int units = 0;
  Activation activation = Activation::kIdentity;
};

// A multilayer perceptron's shape. Default: the authors' 722 -> 256 -> 256 -> 2 with leaky ReLU.
struct Architecture {
  int inputs = 722;
  std::vector<LayerSpec> layers = {
      {256, Activation::kLeakyRelu}, {256, Activation::kLeakyRelu}, {2, Activation::kIdentity}};
  float leaky_slope = 0.01f;

  int outputs() const { return layers.empty() ? inputs : layers.back().units; }
  // Number of weights and biases.
  size_t ParameterCount() const;
  // InvalidArgument unless there are 1..16 layers of 1..4096 units on 1..100000 inputs and the
  // leaky slope is in [0, 1].
  absl::Status Validate() const;
};

// The weights of an MLP. Batches are column-major: one sample per column.
// Layer l computes a_l = f_l(W_l a_{l-1} + b_l) with W_l of units_l x units_{l-1}.
class Mlp {
 public:
  Mlp() = default;
  // Zero weights of the given (valid) architecture.
  explicit Mlp(const Architecture& architecture);

  // PyTorch's default initialisation: W and b uniform in +-1/sqrt(fan_in), from 'seed'.
  void Initialize(uint64_t seed);

  const Architecture& architecture() const { return architecture_; }
  std::vector<Eigen::MatrixXf>& weights() { return weights_; }
  const std::vector<Eigen::MatrixXf>& weights() const { return weights_; }
  std::vector<Eigen::VectorXf>& biases() { return biases_; }
  const std::vector<Eigen::VectorXf>& biases() const { return biases_; }

  // y = MLP(x) for a batch (x: inputs x n); 'scratch' holds the hidden activations and is
  // reused between calls, so repeated calls of one batch size allocate nothing.
  void Forward(const Eigen::Ref<const Eigen::MatrixXf>& x, Eigen::MatrixXf* y,
               std::vector<Eigen::MatrixXf>* scratch) const;

 private:
  Architecture architecture_;
  std::vector<Eigen::MatrixXf> weights_;
  std::vector<Eigen::VectorXf> biases_;
};

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_MLP_H_
