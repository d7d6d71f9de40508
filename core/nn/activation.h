#ifndef MIRAGE_CORE_NN_ACTIVATION_H_
#define MIRAGE_CORE_NN_ACTIVATION_H_

#include <Eigen/Core>
#include <string>

#include "absl/status/statusor.h"

namespace mirage::nn {

// Element-wise activation after a dense layer.
enum class Activation {
  kIdentity = 0,
  kRelu = 1,
  kLeakyRelu = 2,  // x for x > 0, slope * x otherwise
  kTanh = 3,
};

const char* ActivationName(Activation a);
// "identity", "relu", "leaky_relu" or "tanh"; InvalidArgument otherwise.
absl::StatusOr<Activation> ParseActivation(const std::string& name);

// a = f(z), element-wise, in place on 'z'.
void Activate(Activation a, float slope, Eigen::Ref<Eigen::MatrixXf> z);
// delta *= f'(z), element-wise, where 'out' holds a = f(z) (tanh's derivative is 1 - a^2).
void MultiplyByDerivative(Activation a, float slope, const Eigen::Ref<const Eigen::MatrixXf>& out,
                          Eigen::Ref<Eigen::MatrixXf> delta);

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_ACTIVATION_H_
