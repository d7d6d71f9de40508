#include "core/nn/mlp.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/rng.h"

namespace mirage::nn {

size_t Architecture::ParameterCount() const {
  size_t count = 0;
  int fan_in = inputs;
  for (const LayerSpec& l : layers) {
    count += static_cast<size_t>(l.units) * (fan_in + 1);
    fan_in = l.units;
  }
  return count;
}

absl::Status Architecture::Validate() const {
  if (inputs < 1 || inputs > 100000) {
    return absl::InvalidArgumentError(
        absl::StrCat("network inputs must be in [1, 100000], got ", inputs));
  }
  if (layers.empty() || layers.size() > 16) {
    return absl::InvalidArgumentError(
        absl::StrCat("network needs 1 to 16 layers, got ", layers.size()));
  }
  for (size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].units < 1 || layers[i].units > 4096) {
      return absl::InvalidArgumentError(
          absl::StrCat("layer ", i, " units must be in [1, 4096], got ", layers[i].units));
    }
    const int a = static_cast<int>(layers[i].activation);
    if (a < 0 || a > 3) {
      return absl::InvalidArgumentError(absl::StrCat("layer ", i, " has unknown activation ", a));
    }
  }
  if (!(leaky_slope >= 0.0f && leaky_slope <= 1.0f)) {
    return absl::InvalidArgumentError(
        absl::StrCat("leaky_slope must be in [0, 1], got ", leaky_slope));
  }
  return absl::OkStatus();
}

Mlp::Mlp(const Architecture& architecture) : architecture_(architecture) {
  int fan_in = architecture.inputs;
  for (const LayerSpec& l : architecture.layers) {
    weights_.push_back(Eigen::MatrixXf::Zero(l.units, fan_in));
    biases_.push_back(Eigen::VectorXf::Zero(l.units));
    fan_in = l.units;
  }
}

void Mlp::Initialize(uint64_t seed) {
  common::Rng rng(seed);
  for (size_t l = 0; l < weights_.size(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(weights_[l].cols()));
    for (Eigen::Index j = 0; j < weights_[l].cols(); ++j) {
      for (Eigen::Index i = 0; i < weights_[l].rows(); ++i) {
        weights_[l](i, j) = static_cast<float>(rng.Uniform(-bound, bound));
      }
    }
    for (Eigen::Index i = 0; i < biases_[l].size(); ++i) {
      biases_[l](i) = static_cast<float>(rng.Uniform(-bound, bound));
    }
  }
}

void Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXf>& x, Eigen::MatrixXf* y,
                  std::vector<Eigen::MatrixXf>* scratch) const {
  const size_t n = weights_.size();
  scratch->resize(n);
  for (size_t l = 0; l < n; ++l) {
    Eigen::MatrixXf& out = l + 1 == n ? *y : (*scratch)[l];
    const LayerSpec& spec = architecture_.layers[l];
    if (l == 0) {
      out.noalias() = weights_[l] * x;
    } else {
      out.noalias() = weights_[l] * (*scratch)[l - 1];
    }
    out.colwise() += biases_[l];
    Activate(spec.activation, architecture_.leaky_slope, out);
  }
}

}  // namespace mirage::nn
