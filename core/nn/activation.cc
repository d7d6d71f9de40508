#include "core/nn/activation.h"

#include "absl/strings/str_cat.h"

namespace mirage::nn {

const char* ActivationName(Activation a) {
  switch (a) {
    case Activation::kIdentity:
      return "identity";
    case Activation::kRelu:
      return "relu";
    case Activation::kLeakyRelu:
      return "leaky_relu";
    case Activation::kTanh:
      return "tanh";
  }
  return "unknown";
}

absl::StatusOr<Activation> ParseActivation(const std::string& name) {
  for (Activation a :
       {Activation::kIdentity, Activation::kRelu, Activation::kLeakyRelu, Activation::kTanh}) {
    if (name == ActivationName(a)) return a;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown activation '", name, "': expected identity, relu, leaky_relu or tanh"));
}

void Activate(Activation a, float slope, Eigen::Ref<Eigen::MatrixXf> z) {
  switch (a) {
    case Activation::kIdentity:
      return;
    case Activation::kRelu:
      z = z.cwiseMax(0.0f);
      return;
    case Activation::kLeakyRelu:
      // max(z, slope * z) equals leaky ReLU for 0 <= slope <= 1.
      z = z.cwiseMax(slope * z);
      return;
    case Activation::kTanh:
      z = z.array().tanh().matrix();
      return;
  }
}

void MultiplyByDerivative(Activation a, float slope, const Eigen::Ref<const Eigen::MatrixXf>& out,
                          Eigen::Ref<Eigen::MatrixXf> delta) {
  switch (a) {
    case Activation::kIdentity:
      return;
    case Activation::kRelu:
      delta = (out.array() > 0.0f).select(delta, 0.0f);
      return;
    case Activation::kLeakyRelu:
      // The sign of a = f(z) is the sign of z (slope > 0).
      delta = (out.array() > 0.0f).select(delta, slope * delta);
      return;
    case Activation::kTanh:
      delta = (delta.array() * (1.0f - out.array().square())).matrix();
      return;
  }
}

}  // namespace mirage::nn
