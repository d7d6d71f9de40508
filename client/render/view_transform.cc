#include "client/render/view_transform.h"

#include <algorithm>
#include <cmath>

namespace mirage::render {

void MetricBounds::Include(geometry::Vec2 p, double radius) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(radius)) return;
  x_min = std::min(x_min, p.x - radius);
  x_max = std::max(x_max, p.x + radius);
  y_min = std::min(y_min, p.y - radius);
  y_max = std::max(y_max, p.y + radius);
}

ViewTransform::ViewTransform(const MetricBounds& bounds, double margin_m, const PixelRect& rect)
    : rect_(rect) {
  MetricBounds b = bounds;
  if (b.empty()) {
    b = MetricBounds();
    b.Include({0.0, 0.0}, 0.5);
  }
  const double span_x = std::max(b.x_max - b.x_min + 2.0 * margin_m, 1e-3);  // vertical
  const double span_y = std::max(b.y_max - b.y_min + 2.0 * margin_m, 1e-3);  // horizontal
  scale_ = std::min(rect.height / span_x, rect.width / span_y);
  centre_x_ = 0.5 * (b.x_min + b.x_max);
  centre_y_ = 0.5 * (b.y_min + b.y_max);
  centre_u_ = rect.left + 0.5 * rect.width;
  centre_v_ = rect.top + 0.5 * rect.height;
}

MetricBounds ViewTransform::Visible() const {
  MetricBounds b;
  b.x_min = centre_x_ - 0.5 * rect_.height / scale_;
  b.x_max = centre_x_ + 0.5 * rect_.height / scale_;
  b.y_min = centre_y_ - 0.5 * rect_.width / scale_;
  b.y_max = centre_y_ + 0.5 * rect_.width / scale_;
  return b;
}

}  // namespace mirage::render
