#include "core/nn/backprop.h"

namespace mirage::nn {

MlpGradients::MlpGradients(const Mlp& mlp) {
  for (size_t l = 0; l < mlp.weights().size(); ++l) {
    weights.push_back(Eigen::MatrixXf::Zero(mlp.weights()[l].rows(), mlp.weights()[l].cols()));
    biases.push_back(Eigen::VectorXf::Zero(mlp.biases()[l].size()));
  }
}

void MlpGradients::SetZero() {
  for (Eigen::MatrixXf& w : weights) w.setZero();
  for (Eigen::VectorXf& b : biases) b.setZero();
}

void MlpGradients::Add(const MlpGradients& other) {
  for (size_t l = 0; l < weights.size(); ++l) {
    weights[l] += other.weights[l];
    biases[l] += other.biases[l];
  }
}

const Eigen::MatrixXf& Backprop::Forward(const Mlp& mlp,
                                         const Eigen::Ref<const Eigen::MatrixXf>& x) {
  const size_t n = mlp.weights().size();
  activations_.resize(n);
  const Architecture& arch = mlp.architecture();
  for (size_t l = 0; l < n; ++l) {
    Eigen::MatrixXf& a = activations_[l];
    if (l == 0) {
      a.noalias() = mlp.weights()[l] * x;
    } else {
      a.noalias() = mlp.weights()[l] * activations_[l - 1];
    }
    a.colwise() += mlp.biases()[l];
    Activate(arch.layers[l].activation, arch.leaky_slope, a);
  }
  return activations_.back();
}

void Backprop::Backward(const Mlp& mlp, const Eigen::Ref<const Eigen::MatrixXf>& x,
                        Eigen::MatrixXf* dy, MlpGradients* grads) {
  const Architecture& arch = mlp.architecture();
  Eigen::MatrixXf* delta = dy;  // dL/da_l on entry to each step, then dL/dz_l
  for (size_t l = mlp.weights().size(); l-- > 0;) {
    MultiplyByDerivative(arch.layers[l].activation, arch.leaky_slope, activations_[l], *delta);
    if (l == 0) {
      grads->weights[l].noalias() += *delta * x.transpose();
    } else {
      grads->weights[l].noalias() += *delta * activations_[l - 1].transpose();
    }
    grads->biases[l] += delta->rowwise().sum();
    if (l > 0) {
      Eigen::MatrixXf& next = delta == &delta_ ? *dy : delta_;
      next.noalias() = mlp.weights()[l].transpose() * *delta;
      delta = &next;
    }
  }
}

double MeanSquaredError(const Eigen::Ref<const Eigen::MatrixXf>& y,
                        const Eigen::Ref<const Eigen::MatrixXf>& target, Eigen::MatrixXf* dy,
                        double scale_size) {
  const double size = scale_size > 0.0 ? scale_size : static_cast<double>(y.size());
  if (dy != nullptr) {
    *dy = (y - target) * static_cast<float>(2.0 / size);
  }
  return static_cast<double>((y - target).squaredNorm()) / static_cast<double>(y.size());
}

}  // namespace mirage::nn
