#include "client/render/plot_frame.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "client/render/style.h"

namespace mirage::render {
namespace {

// Centre of the pixel row/column nearest 'p', so 1 px lines stay crisp in PNGs.
double Snap(double p) { return std::floor(p) + 0.5; }

bool IsWholeMetre(double m) { return std::abs(m - std::round(m)) < 1e-6; }

// "1", "-0.5", "2.5": metres with no trailing zeros and no "-0".
std::string FormatMetres(double m) {
  if (std::abs(m) < 1e-9) m = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", m);
  return buffer;
}

// Multiples of 'step' within [lo, hi].
template <typename F>
void ForEachMultiple(double lo, double hi, double step, F&& f) {
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + 1e-9; k += 1.0) f(k * step);
}

}  // namespace

void DrawGrid(Canvas& canvas, const ViewTransform& view, double step_m) {
  const PixelRect& r = view.rect();
  const MetricBounds visible = view.Visible();
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, r.left, r.top, r.width, r.height);
  cairo_clip(cr);
  const Colour minor = kGridColour;
  const Colour major = kGridColour.WithAlpha(2.0 * kGridColour.alpha);
  ForEachMultiple(visible.x_min, visible.x_max, step_m, [&](double x) {
    const double v = Snap(view.ToPixel({x, 0.0}).v);
    canvas.Line({r.left, v}, {r.right(), v}, IsWholeMetre(x) ? major : minor, 1.0);
  });
  ForEachMultiple(visible.y_min, visible.y_max, step_m, [&](double y) {
    const double u = Snap(view.ToPixel({0.0, y}).u);
    canvas.Line({u, r.top}, {u, r.bottom()}, IsWholeMetre(y) ? major : minor, 1.0);
  });
  cairo_restore(cr);
}

void DrawAxes(Canvas& canvas, const ViewTransform& view, double font_px) {
  const PixelRect& r = view.rect();
  const MetricBounds visible = view.Visible();
  const double span = std::min(visible.x_max - visible.x_min, visible.y_max - visible.y_min);
  const double step = span > 3.0 ? 1.0 : 0.5;
  const double tick = 0.35 * font_px;
  const double label_px = 0.9 * font_px;
  canvas.StrokeRect({Snap(r.left), Snap(r.top), std::round(r.width), std::round(r.height)},
                    kMutedInkColour, 1.0);
  ForEachMultiple(visible.x_min, visible.x_max, step, [&](double x) {
    const double v = Snap(view.ToPixel({x, 0.0}).v);
    canvas.Line({r.left - tick, v}, {r.left, v}, kMutedInkColour, 1.0);
    canvas.Text(FormatMetres(x), {r.left - tick - 0.25 * font_px, v}, label_px, kMutedInkColour,
                Canvas::HAlign::kRight, Canvas::VAlign::kMiddle);
  });
  ForEachMultiple(visible.y_min, visible.y_max, step, [&](double y) {
    const double u = Snap(view.ToPixel({0.0, y}).u);
    canvas.Line({u, r.bottom()}, {u, r.bottom() + tick}, kMutedInkColour, 1.0);
    canvas.Text(FormatMetres(y), {u, r.bottom() + tick + 0.15 * font_px}, label_px, kMutedInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
  });
  // Arrows in the titles point the way each axis grows on the page.
  canvas.Text("x [m], forward \u2192", {r.left - 3.3 * font_px, r.top + 0.5 * r.height}, font_px,
              kInkColour, Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, false, 0.5 * M_PI);
  canvas.Text("\u2190 y [m], left", {r.left + 0.5 * r.width, r.bottom() + 2.1 * font_px}, font_px,
              kInkColour, Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
}

void DrawScaleBar(Canvas& canvas, const ViewTransform& view, double font_px) {
  const PixelRect& r = view.rect();
  const double length = view.scale();  // 1 m
  const double pad = 0.6 * font_px;
  const double label_px = 0.9 * font_px;
  const PixelRect box{r.right() - 0.6 * font_px - length - 2.0 * pad,
                      r.bottom() - 0.6 * font_px - 2.6 * font_px, length + 2.0 * pad,
                      2.6 * font_px};
  canvas.FillRect(box, kPaperColour.WithAlpha(0.85));
  const double v = box.bottom() - pad;
  const double u0 = box.left + pad, u1 = box.right() - pad;
  cairo_t* cr = canvas.cr();
  canvas.SetColour(kInkColour);
  canvas.SetLine(2.5 * canvas.unit());
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr, u0, v);
  cairo_line_to(cr, u1, v);
  cairo_stroke(cr);
  canvas.SetLine(1.5 * canvas.unit());
  for (double u : {u0, u1}) {
    cairo_move_to(cr, u, v - 0.45 * font_px);
    cairo_line_to(cr, u, v + 0.2 * font_px);
  }
  cairo_stroke(cr);
  canvas.Text("1 m", {0.5 * (u0 + u1), v - 0.5 * font_px}, label_px, kInkColour,
              Canvas::HAlign::kCentre, Canvas::VAlign::kBottom);
}

void DrawAxisKey(Canvas& canvas, const ViewTransform& view, double font_px) {
  const PixelRect& r = view.rect();
  const double arm = 2.4 * font_px;
  const PixelRect box{r.right() - 0.6 * font_px - 4.0 * font_px, r.top + 0.6 * font_px,
                      4.0 * font_px, 4.0 * font_px};
  canvas.FillRect(box, kPaperColour.WithAlpha(0.85));
  const PixelPoint origin{box.right() - 0.9 * font_px, box.bottom() - 0.9 * font_px};
  const double head = 0.6 * font_px;
  canvas.Arrow(origin, {origin.u, origin.v - arm}, kInkColour, 1.5 * canvas.unit(), head);
  canvas.Arrow(origin, {origin.u - arm, origin.v}, kInkColour, 1.5 * canvas.unit(), head);
  const double label_px = 0.9 * font_px;
  canvas.Text("x", {origin.u - 0.35 * font_px, origin.v - arm + 0.1 * font_px}, label_px,
              kInkColour, Canvas::HAlign::kRight, Canvas::VAlign::kTop);
  canvas.Text("y", {origin.u - arm + 0.1 * font_px, origin.v - 0.3 * font_px}, label_px, kInkColour,
              Canvas::HAlign::kLeft, Canvas::VAlign::kBottom);
}

}  // namespace mirage::render
