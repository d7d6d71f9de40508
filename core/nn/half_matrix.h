#ifndef MIRAGE_CORE_NN_HALF_MATRIX_H_
#define MIRAGE_CORE_NN_HALF_MATRIX_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace mirage::nn {

// A weight matrix stored row-major in IEEE half precision for single-sample inference: half the
// bytes of float, so the default network's two large layers (0.5 MB instead of 1 MB) stay in
// a core's L2 cache. Products accumulate in float. Weight rounding is at most 2^-11 relative;
// on the shipped planners commands change by under 3e-3 m/s or rad/s, even on random scans
// (tests/core/nn/half_matrix_test.cc).
// Without F16C and AVX-512 at build time (or for layers over 4096 inputs) it keeps float
// weights and computes the same product.
class HalfMatrix {
 public:
  HalfMatrix() = default;
  explicit HalfMatrix(const Eigen::MatrixXf& m);

  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  // y = M x + bias (x: cols values, y and bias: rows values).
  void MultiplyAdd(const float* x, const float* bias, float* y) const;

 private:
  static constexpr Eigen::Index kMaxHalfCols = 4096;
  void MultiplyAddHalf(const float* x, const float* bias, float* y) const;

  Eigen::Index rows_ = 0, cols_ = 0, stride_ = 0;  // stride: cols rounded up to 16
  bool half_path_ = false;
  std::vector<uint16_t> half_;  // rows x stride, zero padded
  Eigen::MatrixXf full_;        // without F16C / AVX-512, or for very wide layers
};

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_HALF_MATRIX_H_
