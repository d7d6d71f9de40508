#include "core/nn/half_matrix.h"

#if defined(__AVX512F__) && defined(__F16C__)
#include <immintrin.h>
#define MIRAGE_HALF_GEMV 1
#endif

#include <algorithm>

namespace mirage::nn {

HalfMatrix::HalfMatrix(const Eigen::MatrixXf& m)
    : rows_(m.rows()), cols_(m.cols()), stride_((m.cols() + 15) / 16 * 16) {
#ifdef MIRAGE_HALF_GEMV
  half_path_ = stride_ <= kMaxHalfCols;
#endif
  if (!half_path_) {
    full_ = m;
    return;
  }
#ifdef MIRAGE_HALF_GEMV
  half_.assign(static_cast<size_t>(rows_ * stride_), 0);
  for (Eigen::Index r = 0; r < rows_; ++r) {
    for (Eigen::Index c = 0; c < cols_; ++c) {
      half_[static_cast<size_t>(r * stride_ + c)] =
          _cvtss_sh(m(r, c), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    }
  }
#endif
}

void HalfMatrix::MultiplyAdd(const float* x, const float* bias, float* y) const {
#ifdef MIRAGE_HALF_GEMV
  if (half_path_) {
    MultiplyAddHalf(x, bias, y);
    return;
  }
#endif
  Eigen::Map<Eigen::VectorXf> out(y, rows_);
  out.noalias() = full_ * Eigen::Map<const Eigen::VectorXf>(x, cols_);
  out += Eigen::Map<const Eigen::VectorXf>(bias, rows_);
}

#ifdef MIRAGE_HALF_GEMV
void HalfMatrix::MultiplyAddHalf(const float* x, const float* bias, float* y) const {
  // x padded to the stride with zeros so every row is whole 16-lane blocks.
  alignas(64) float xs[4096 + 16];
  const Eigen::Index blocks = stride_ / 16;
  for (Eigen::Index c = 0; c < stride_; ++c) xs[c] = c < cols_ ? x[c] : 0.0f;
  for (Eigen::Index r = 0; r < rows_; r += 4) {
    // Four rows at a time share each load of x.
    const Eigen::Index n = std::min<Eigen::Index>(4, rows_ - r);
    __m512 acc[4] = {_mm512_setzero_ps(), _mm512_setzero_ps(), _mm512_setzero_ps(),
                     _mm512_setzero_ps()};
    for (Eigen::Index b = 0; b < blocks; ++b) {
      const __m512 xv = _mm512_load_ps(xs + 16 * b);
      for (Eigen::Index k = 0; k < n; ++k) {
        const auto* w = reinterpret_cast<const __m256i*>(half_.data() + (r + k) * stride_ + 16 * b);
        acc[k] = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(w)), xv, acc[k]);
      }
    }
    for (Eigen::Index k = 0; k < n; ++k) y[r + k] = _mm512_reduce_add_ps(acc[k]) + bias[r + k];
  }
}
#endif

}  // namespace mirage::nn
