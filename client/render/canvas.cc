#include "client/render/canvas.h"

#include <algorithm>
#include <cmath>

namespace mirage::render {

void Canvas::SetColour(const Colour& c) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, c.alpha); }

void Canvas::SetLine(double width, std::initializer_list<double> dash) {
  cairo_set_line_width(cr_, width);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_dash(cr_, dash.size() == 0 ? nullptr : dash.begin(), static_cast<int>(dash.size()),
                 0.0);
}

void Canvas::FillRect(const PixelRect& r, const Colour& c) {
  SetColour(c);
  cairo_rectangle(cr_, r.left, r.top, r.width, r.height);
  cairo_fill(cr_);
}

void Canvas::StrokeRect(const PixelRect& r, const Colour& c, double width) {
  SetColour(c);
  SetLine(width);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_MITER);
  cairo_rectangle(cr_, r.left, r.top, r.width, r.height);
  cairo_stroke(cr_);
}

void Canvas::Line(PixelPoint a, PixelPoint b, const Colour& c, double width,
                  std::initializer_list<double> dash) {
  SetColour(c);
  SetLine(width, dash);
  cairo_move_to(cr_, a.u, a.v);
  cairo_line_to(cr_, b.u, b.v);
  cairo_stroke(cr_);
}

void Canvas::Polyline(const std::vector<PixelPoint>& points, const Colour& c, double width,
                      std::initializer_list<double> dash) {
  if (points.size() < 2) return;
  SetColour(c);
  SetLine(width, dash);
  cairo_move_to(cr_, points[0].u, points[0].v);
  for (size_t k = 1; k < points.size(); ++k) cairo_line_to(cr_, points[k].u, points[k].v);
  cairo_stroke(cr_);
}

void Canvas::Polygon(const std::vector<PixelPoint>& points, const Colour& fill, const Colour& edge,
                     double edge_width) {
  if (points.size() < 3) return;
  cairo_move_to(cr_, points[0].u, points[0].v);
  for (size_t k = 1; k < points.size(); ++k) cairo_line_to(cr_, points[k].u, points[k].v);
  cairo_close_path(cr_);
  if (fill.alpha > 0.0) {
    SetColour(fill);
    cairo_fill_preserve(cr_);
  }
  if (edge_width > 0.0) {
    SetColour(edge);
    SetLine(edge_width);
    cairo_stroke(cr_);
  }
  cairo_new_path(cr_);
}

void Canvas::Dot(PixelPoint centre, double radius, const Colour& fill) {
  SetColour(fill);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, centre.u, centre.v, radius, 0.0, 2.0 * M_PI);
  cairo_fill(cr_);
}

void Canvas::Ring(PixelPoint centre, double radius, const Colour& c, double width) {
  SetColour(c);
  SetLine(width);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, centre.u, centre.v, radius, 0.0, 2.0 * M_PI);
  cairo_stroke(cr_);
}

void Canvas::Arrow(PixelPoint from, PixelPoint to, const Colour& c, double width, double head) {
  const double du = to.u - from.u, dv = to.v - from.v;
  const double n = std::hypot(du, dv);
  if (n < 1e-9) return;
  // Stop the shaft inside the head so its round cap does not poke through the tip.
  const double shaft = std::max(n - 0.6 * head, 0.0) / n;
  Line(from, {from.u + du * shaft, from.v + dv * shaft}, c, width);
  ArrowHead(to, du, dv, head, c);
}

void Canvas::ArrowHead(PixelPoint tip, double du, double dv, double length, const Colour& c) {
  const double n = std::hypot(du, dv);
  if (n < 1e-12) return;
  const double ux = du / n, uy = dv / n;  // along
  const double px = -uy, py = ux;         // across
  const double half = 0.45 * length;
  const PixelPoint base{tip.u - ux * length, tip.v - uy * length};
  SetColour(c);
  cairo_move_to(cr_, tip.u, tip.v);
  cairo_line_to(cr_, base.u + px * half, base.v + py * half);
  cairo_line_to(cr_, base.u + ux * 0.25 * length, base.v + uy * 0.25 * length);
  cairo_line_to(cr_, base.u - px * half, base.v - py * half);
  cairo_close_path(cr_);
  cairo_fill(cr_);
}

void Canvas::SelectFont(double size, bool bold) {
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
}

void Canvas::Text(const std::string& text, PixelPoint at, double size, const Colour& c, HAlign h,
                  VAlign v, bool bold, double angle) {
  if (text.empty()) return;
  SelectFont(size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, text.c_str(), &ext);
  cairo_font_extents_t font;
  cairo_font_extents(cr_, &font);
  double dx = 0.0, dy = 0.0;  // offset of the baseline origin from the anchor, text frame
  if (h == HAlign::kCentre) dx = -0.5 * ext.x_advance;
  if (h == HAlign::kRight) dx = -ext.x_advance;
  // Vertical placement uses the font's ascent/descent, so neighbouring labels line up.
  if (v == VAlign::kTop) dy = font.ascent;
  if (v == VAlign::kMiddle) dy = 0.5 * (font.ascent - font.descent);
  if (v == VAlign::kBottom) dy = -font.descent;
  cairo_save(cr_);
  cairo_translate(cr_, at.u, at.v);
  cairo_rotate(cr_, -angle);
  SetColour(c);
  cairo_move_to(cr_, dx, dy);
  cairo_show_text(cr_, text.c_str());
  cairo_new_path(cr_);
  cairo_restore(cr_);
}

double Canvas::TextWidth(const std::string& text, double size, bool bold) {
  SelectFont(size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, text.c_str(), &ext);
  return ext.x_advance;
}

double Canvas::FitTextSize(const std::string& text, double size, double max_width, bool bold) {
  const double width = TextWidth(text, size, bold);
  if (width <= max_width || width <= 0.0) return size;
  return std::max(size * max_width / width, 0.5 * size);
}

}  // namespace mirage::render
