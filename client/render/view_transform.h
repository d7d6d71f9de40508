#ifndef MIRAGE_CLIENT_RENDER_VIEW_TRANSFORM_H_
#define MIRAGE_CLIENT_RENDER_VIEW_TRANSFORM_H_

#include "core/geometry/pose.h"

namespace mirage::render {

// A point on the image, pixels: u to the right, v down (Cairo device space).
struct PixelPoint {
  double u = 0.0;
  double v = 0.0;
};

// An axis-aligned rectangle on the image, pixels.
struct PixelRect {
  double left = 0.0;
  double top = 0.0;
  double width = 0.0;
  double height = 0.0;

  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

// An axis-aligned region of the robot frame, metres. Starts empty.
struct MetricBounds {
  double x_min = 1e300;
  double x_max = -1e300;
  double y_min = 1e300;
  double y_max = -1e300;

  bool empty() const { return x_min > x_max || y_min > y_max; }
  // Grows to hold the disc of 'radius' metres around 'p' (a point when radius is 0);
  // non-finite input is ignored.
  void Include(geometry::Vec2 p, double radius = 0.0);
};

// Maps the robot frame (metres; x forward, y left) to image pixels with x pointing up the page
// and y pointing left, at equal scale on both axes.
class ViewTransform {
 public:
  // Fits 'bounds' grown by 'margin_m' on every side, centred, into 'rect'. Empty bounds fit
  // a 1 m square around the origin.
  ViewTransform(const MetricBounds& bounds, double margin_m, const PixelRect& rect);

  PixelPoint ToPixel(geometry::Vec2 p) const {
    return {centre_u_ - (p.y - centre_y_) * scale_, centre_v_ - (p.x - centre_x_) * scale_};
  }
  // Pixels per metre.
  double scale() const { return scale_; }
  const PixelRect& rect() const { return rect_; }
  // The robot-frame region the whole rectangle shows (wider than the fitted bounds on one axis).
  MetricBounds Visible() const;

 private:
  PixelRect rect_;
  double scale_ = 1.0;
  double centre_x_ = 0.0;  // robot frame, metres: shown at the rectangle's centre
  double centre_y_ = 0.0;
  double centre_u_ = 0.0;  // pixels
  double centre_v_ = 0.0;
};

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_VIEW_TRANSFORM_H_
