#include "core/nn/half_matrix.h"

#include <gtest/gtest.h>

#include "core/common/rng.h"
#include "core/nn/model.h"
#include "proto/convert/model_file.h"

namespace mirage::nn {
namespace {

TEST(HalfMatrixTest, ProductMatchesFloatWithinHalfPrecision) {
  common::Rng rng(1);
  for (auto [rows, cols] : {std::pair<int, int>{256, 722}, {2, 256}, {5, 3}, {17, 33}}) {
    Eigen::MatrixXf m(rows, cols);
    Eigen::VectorXf x(cols), b(rows);
    for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = static_cast<float>(rng.Uniform(-0.1, 0.1));
    for (Eigen::Index i = 0; i < cols; ++i) x(i) = static_cast<float>(rng.Uniform(-3, 3));
    for (Eigen::Index i = 0; i < rows; ++i) b(i) = static_cast<float>(rng.Normal());
    const Eigen::VectorXf want = m * x + b;
    Eigen::VectorXf got(rows);
    HalfMatrix(m).MultiplyAdd(x.data(), b.data(), got.data());
    // Each weight rounds by at most 2^-11 relative: the error is bounded by sum |w x| 2^-11.
    const Eigen::VectorXf bound = (m.cwiseAbs() * x.cwiseAbs()) * (1.0f / 2048.0f);
    for (int r = 0; r < rows; ++r) {
      EXPECT_LE(std::abs(got(r) - want(r)), bound(r) + 1e-5f)
          << rows << "x" << cols << " row " << r;
    }
  }
}

TEST(HalfMatrixTest, ShippedPlannersChangeByUnderThreeThousandths) {
  common::Rng rng(2);
  for (const char* name : {"lfh-0.4", "lfh-1.0", "hlsd-0.4", "hlsd-1.0"}) {
    const Model m = *proto_convert::ReadModelFile(std::string(MIRAGE_SOURCE_DIR) + "/models/" +
                                                  name + ".model");
    Predictor predictor(m);
    Eigen::MatrixXf x(m.encoding.size(), 1), y;
    std::vector<Eigen::MatrixXf> scratch;
    std::vector<float> ranges(720);
    for (int trial = 0; trial < 50; ++trial) {
      for (float& r : ranges) r = static_cast<float>(rng.Uniform(0.2, 2.5));
      const double a = rng.Uniform(-M_PI, M_PI);
      const geometry::Vec2 goal{std::cos(a), std::sin(a)};
      const robot::Twist fast = predictor.Predict(ranges.data(), goal, {0.4, 0.0});
      EncodeInput(m, ranges.data(), goal, {0.4, 0.0}, x.data());
      m.mlp.Forward(x, &y, &scratch);  // float reference
      EXPECT_NEAR(fast.v, y(0) * m.output_std(0) + m.output_mean(0), 3e-3) << name;
      EXPECT_NEAR(fast.w, y(1) * m.output_std(1) + m.output_mean(1), 3e-3) << name;
    }
  }
}

}  // namespace
}  // namespace mirage::nn
