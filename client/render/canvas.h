#ifndef MIRAGE_CLIENT_RENDER_CANVAS_H_
#define MIRAGE_CLIENT_RENDER_CANVAS_H_

#include <cairo.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "client/render/style.h"
#include "client/render/view_transform.h"

namespace mirage::render {

// Thin drawing helpers over a Cairo context, all in pixels (see ViewTransform for metres).
// Does not own the context. Line widths and sizes are pixels; text uses the Cairo toy API
// with DejaVu Sans.
class Canvas {
 public:
  enum class HAlign { kLeft, kCentre, kRight };
  enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

  explicit Canvas(cairo_t* cr) : cr_(cr) {}
  cairo_t* cr() const { return cr_; }
  // Pixels per unit of mark size (line widths, dot radii of the data layers), so marks keep
  // their weight relative to the panel at any panel_px.
  double unit() const { return unit_; }
  void set_unit(double unit) { unit_ = unit; }

  void SetColour(const Colour& c);
  // Line width, round caps and joins, and a dash pattern (solid when empty).
  void SetLine(double width, std::initializer_list<double> dash = {});

  void FillRect(const PixelRect& r, const Colour& c);
  void StrokeRect(const PixelRect& r, const Colour& c, double width);
  void Line(PixelPoint a, PixelPoint b, const Colour& c, double width,
            std::initializer_list<double> dash = {});
  // An open polyline through 'points' (nothing for fewer than two).
  void Polyline(const std::vector<PixelPoint>& points, const Colour& c, double width,
                std::initializer_list<double> dash = {});
  // A closed polygon: filled with 'fill' unless its alpha is 0, then its edge stroked with
  // 'edge' unless 'edge_width' is 0.
  void Polygon(const std::vector<PixelPoint>& points, const Colour& fill, const Colour& edge,
               double edge_width);
  void Dot(PixelPoint centre, double radius, const Colour& fill);
  void Ring(PixelPoint centre, double radius, const Colour& c, double width);
  // A line from 'from' to 'to' with a filled triangular head of length 'head' at 'to'.
  void Arrow(PixelPoint from, PixelPoint to, const Colour& c, double width, double head);
  // A filled arrowhead with its tip at 'tip', pointing along (du, dv) (any length).
  void ArrowHead(PixelPoint tip, double du, double dv, double length, const Colour& c);

  // Text of height 'size' anchored at 'at'; 'angle' in radians, counter-clockwise on the page.
  void Text(const std::string& text, PixelPoint at, double size, const Colour& c,
            HAlign h = HAlign::kLeft, VAlign v = VAlign::kBaseline, bool bold = false,
            double angle = 0.0);
  // Advance width of 'text' at 'size', pixels.
  double TextWidth(const std::string& text, double size, bool bold = false);
  // The largest size <= 'size' (and >= half of it) at which 'text' is at most 'max_width' wide.
  double FitTextSize(const std::string& text, double size, double max_width, bool bold = false);

 private:
  void SelectFont(double size, bool bold);

  cairo_t* cr_;
  double unit_ = 1.0;
};

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_CANVAS_H_
