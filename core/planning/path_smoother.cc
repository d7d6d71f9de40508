#include "core/planning/path_smoother.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace mirage::planning {
namespace {

// The hat matrix H = A (A^T A)^-1 A^T of a polynomial fit over 'window' evenly spaced points:
// row k gives the fitted value at point k as a weighted sum of the window's values.
Eigen::MatrixXd HatMatrix(int window, int order) {
  Eigen::MatrixXd a(window, order + 1);
  const double centre = 0.5 * (window - 1);
  for (int i = 0; i < window; ++i) {
    double x = 1.0;
    const double t = (i - centre) / std::max(centre, 1.0);  // scaled for conditioning
    for (int p = 0; p <= order; ++p) {
      a(i, p) = x;
      x *= t;
    }
  }
  const Eigen::MatrixXd pinv = a.completeOrthogonalDecomposition().pseudoInverse();
  return a * pinv;
}

}  // namespace

std::vector<geometry::Vec2> ResamplePath(const std::vector<geometry::Vec2>& path, double spacing,
                                         double max_length) {
  if (path.size() < 2 || !(spacing > 0.0)) return path;
  std::vector<geometry::Vec2> out{path.front()};
  double carried = 0.0;  // arc length since the last output point
  double arc = 0.0;      // arc length of the output so far
  for (size_t i = 1; i < path.size(); ++i) {
    const geometry::Vec2 a = path[i - 1];
    const geometry::Vec2 d = path[i] - a;
    const double len = d.Norm();
    if (!(len > 0.0)) continue;
    double s = spacing - carried;
    while (s <= len) {
      out.push_back(a + d * (s / len));
      arc += spacing;
      if (arc > max_length) return out;
      s += spacing;
    }
    carried = len - (s - spacing);
  }
  if ((out.back() - path.back()).Norm() > 1e-9) {
    if ((out.back() - path.back()).Norm() < 0.25 * spacing && out.size() > 1) out.pop_back();
    out.push_back(path.back());
  }
  return out;
}

std::vector<geometry::Vec2> SavitzkyGolay(const std::vector<geometry::Vec2>& path, int window,
                                          int order) {
  const int n = static_cast<int>(path.size());
  if (order < 0 || n <= order + 1) return path;
  window = std::min(window, n % 2 == 1 ? n : n - 1);
  if (window % 2 == 0) --window;
  if (window <= order) return path;
  const Eigen::MatrixXd h = HatMatrix(window, order);
  const int half = window / 2;
  std::vector<geometry::Vec2> out(path.size());
  for (int i = 0; i < n; ++i) {
    // The window used for point i, and i's row in it.
    const int start = std::clamp(i - half, 0, n - window);
    const int row = i - start;
    geometry::Vec2 v;
    for (int k = 0; k < window; ++k) {
      v.x += h(row, k) * path[start + k].x;
      v.y += h(row, k) * path[start + k].y;
    }
    out[i] = v;
  }
  return out;
}

}  // namespace mirage::planning
