#include "core/nn/backprop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/rng.h"
#include "core/nn/adam.h"

namespace mirage::nn {
namespace {

// A small network whose every layer uses 'activation' (the last one too), in double-checked
// float: gradients from Backprop must match central finite differences of the MSE loss.
void CheckGradients(Activation activation) {
  Architecture arch;
  arch.inputs = 5;
  arch.leaky_slope = 0.1f;
  arch.layers = {{7, activation}, {6, activation}, {3, activation}};
  Mlp mlp(arch);
  mlp.Initialize(3);
  common::Rng rng(4);
  Eigen::MatrixXf x(5, 4), target(3, 4);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = static_cast<float>(rng.Uniform(-1, 1));
  for (Eigen::Index i = 0; i < target.size(); ++i) target(i) = static_cast<float>(rng.Normal());

  Backprop bp;
  MlpGradients grads(mlp);
  Eigen::MatrixXf dy;
  MeanSquaredError(bp.Forward(mlp, x), target, &dy);
  bp.Backward(mlp, x, &dy, &grads);

  auto loss = [&]() {
    Backprop probe;
    return MeanSquaredError(probe.Forward(mlp, x), target, nullptr);
  };
  const float h = 1e-2f;
  int checked = 0;
  for (size_t l = 0; l < mlp.weights().size(); ++l) {
    auto check = [&](float* p, float analytic, const char* what, Eigen::Index i) {
      const float saved = *p;
      *p = saved + h;
      const double up = loss();
      *p = saved - h;
      const double down = loss();
      *p = saved;
      const double numeric = (up - down) / (2.0 * h);
      // ReLU kinks: skip parameters whose perturbation crosses one (the loss is not smooth).
      const double second = std::abs(up + down - 2.0 * loss());
      if ((activation == Activation::kRelu || activation == Activation::kLeakyRelu) &&
          second > 1e-3 * std::max(1.0, std::abs(numeric))) {
        return;
      }
      EXPECT_NEAR(analytic, numeric, 2e-3 + 2e-2 * std::abs(numeric))
          << ActivationName(activation) << " layer " << l << " " << what << " " << i;
      ++checked;
    };
    for (Eigen::Index i = 0; i < mlp.weights()[l].size(); ++i) {
      check(mlp.weights()[l].data() + i, grads.weights[l].data()[i], "weight", i);
    }
    for (Eigen::Index i = 0; i < mlp.biases()[l].size(); ++i) {
      check(mlp.biases()[l].data() + i, grads.biases[l].data()[i], "bias", i);
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(BackpropTest, GradientsMatchFiniteDifferencesIdentity) {
  CheckGradients(Activation::kIdentity);
}
TEST(BackpropTest, GradientsMatchFiniteDifferencesTanh) { CheckGradients(Activation::kTanh); }
TEST(BackpropTest, GradientsMatchFiniteDifferencesRelu) { CheckGradients(Activation::kRelu); }
TEST(BackpropTest, GradientsMatchFiniteDifferencesLeakyRelu) {
  CheckGradients(Activation::kLeakyRelu);
}

TEST(BackpropTest, BackwardAccumulatesAndSplitsLikeOneBatch) {
  // Gradients of a batch equal the sum of its halves' gradients when each half is scaled by
  // the whole batch's size - the data-parallel trainer relies on it.
  Mlp mlp(Architecture{6, {{8, Activation::kLeakyRelu}, {2, Activation::kIdentity}}, 0.01f});
  mlp.Initialize(1);
  common::Rng rng(2);
  Eigen::MatrixXf x(6, 10), t(2, 10);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = static_cast<float>(rng.Normal());
  for (Eigen::Index i = 0; i < t.size(); ++i) t(i) = static_cast<float>(rng.Normal());
  Backprop bp;
  MlpGradients whole(mlp), halves(mlp);
  Eigen::MatrixXf dy;
  MeanSquaredError(bp.Forward(mlp, x), t, &dy);
  bp.Backward(mlp, x, &dy, &whole);
  for (int h = 0; h < 2; ++h) {
    const Eigen::MatrixXf xs = x.middleCols(5 * h, 5), ts = t.middleCols(5 * h, 5);
    MeanSquaredError(bp.Forward(mlp, xs), ts, &dy, 20.0);
    bp.Backward(mlp, xs, &dy, &halves);
  }
  for (size_t l = 0; l < whole.weights.size(); ++l) {
    EXPECT_TRUE(whole.weights[l].isApprox(halves.weights[l], 1e-5f));
    EXPECT_TRUE(whole.biases[l].isApprox(halves.biases[l], 1e-5f));
  }
}

TEST(AdamTest, MatchesTheTextbookUpdate) {
  Mlp mlp(Architecture{1, {{1, Activation::kIdentity}}, 0.01f});
  mlp.weights()[0](0, 0) = 1.0f;
  MlpGradients g(mlp);
  Adam adam(mlp);
  double m = 0, v = 0, p = 1.0;
  for (int t = 1; t <= 5; ++t) {
    const double grad = 0.5 * t;
    g.weights[0](0, 0) = static_cast<float>(grad);
    adam.Step(g, 0.1, &mlp);
    m = 0.9 * m + 0.1 * grad;
    v = 0.999 * v + 0.001 * grad * grad;
    const double mhat = m / (1 - std::pow(0.9, t)), vhat = v / (1 - std::pow(0.999, t));
    p -= 0.1 * mhat / (std::sqrt(vhat) + 1e-8);
    EXPECT_NEAR(mlp.weights()[0](0, 0), p, 1e-5) << "step " << t;
  }
}

TEST(ArchitectureTest, ValidateAndCount) {
  Architecture a;
  EXPECT_TRUE(a.Validate().ok());
  EXPECT_EQ(a.ParameterCount(), 722u * 256 + 256 + 256 * 256 + 256 + 256 * 2 + 2);
  a.layers.clear();
  EXPECT_FALSE(a.Validate().ok());
  a = Architecture{};
  a.leaky_slope = 2.0f;
  EXPECT_FALSE(a.Validate().ok());
  EXPECT_FALSE(ParseActivation("swish").ok());
  EXPECT_EQ(*ParseActivation("tanh"), Activation::kTanh);
}

}  // namespace
}  // namespace mirage::nn
