#include "tests/support/swept_hulls.h"

#include <algorithm>

namespace mirage::testing {
namespace {

using geometry::Vec2;

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<Vec2> ConvexHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  auto cross = [](Vec2 o, Vec2 a, Vec2 b) { return (a - o).Cross(b - o); };
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

bool ConvexPolygon::Contains(Vec2 p, double tolerance) const {
  const size_t n = vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = vertices[i], b = vertices[(i + 1) % n];
    const Vec2 e = b - a;
    // Signed distance outside edge a-b (positive = outside for a CCW polygon).
    const double outside = -e.Cross(p - a) / e.Norm();
    if (outside > tolerance) return false;
  }
  return true;
}

SweptHulls::SweptHulls(const hallucination::SweptFootprint& swept) {
  const auto& boxes = swept.boxes();
  for (size_t k = 0; k < boxes.size(); ++k) {
    std::vector<Vec2> corners;
    for (size_t j = k; j <= std::min(k + 1, boxes.size() - 1); ++j) {
      for (int c = 0; c < 4; ++c) corners.push_back(boxes[j].Corner(c));
    }
    Vec2 centre{};
    for (const Vec2& c : corners) centre = centre + c * (1.0 / static_cast<double>(corners.size()));
    double radius = 0.0;
    for (const Vec2& c : corners) radius = std::max(radius, (c - centre).Norm());
    hulls_.push_back({ConvexHull(corners)});
    centres_.push_back(centre);
    radii_.push_back(radius);
  }
}

bool SweptHulls::Contains(Vec2 p, double tolerance) const {
  for (size_t k = 0; k < hulls_.size(); ++k) {
    if ((p - centres_[k]).Norm() > radii_[k] + std::max(tolerance, 0.0)) continue;
    if (hulls_[k].Contains(p, tolerance)) return true;
  }
  return false;
}

}  // namespace mirage::testing
