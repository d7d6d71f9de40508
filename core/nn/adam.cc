#include "core/nn/adam.h"

#include <cmath>

namespace mirage::nn {
namespace {

// One parameter block's update; Eigen vectorises the whole expression (sqrt included).
template <typename P>
void Update(const P& g, float b1, float b2, float step, float eps, float bias2_sqrt, P& m, P& v,
            P& p) {
  m = b1 * m + (1.0f - b1) * g;
  v = (b2 * v.array() + (1.0f - b2) * g.array().square()).matrix();
  p.array() -= step * m.array() / (v.array().sqrt() / bias2_sqrt + eps);
}

}  // namespace

Adam::Adam(const Mlp& mlp, double beta1, double beta2, double epsilon)
    : beta1_(beta1), beta2_(beta2), epsilon_(epsilon), m_(mlp), v_(mlp) {}

void Adam::Step(const MlpGradients& grads, double lr, Mlp* mlp) {
  ++steps_;
  const double bias1 = 1.0 - std::pow(beta1_, steps_);
  const double bias2 = 1.0 - std::pow(beta2_, steps_);
  const auto step = static_cast<float>(lr / bias1);
  const auto b1 = static_cast<float>(beta1_), b2 = static_cast<float>(beta2_);
  const auto eps = static_cast<float>(epsilon_);
  const auto bias2_sqrt = static_cast<float>(std::sqrt(bias2));
  for (size_t l = 0; l < grads.weights.size(); ++l) {
    Update(grads.weights[l], b1, b2, step, eps, bias2_sqrt, m_.weights[l], v_.weights[l],
           mlp->weights()[l]);
    Update(grads.biases[l], b1, b2, step, eps, bias2_sqrt, m_.biases[l], v_.biases[l],
           mlp->biases()[l]);
  }
}

}  // namespace mirage::nn
