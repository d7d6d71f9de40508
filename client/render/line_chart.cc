#include "client/render/line_chart.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/render/canvas.h"
#include "client/render/image_file.h"
#include "client/render/legend.h"
#include "client/render/view_transform.h"

namespace mirage::render {
namespace {

// At most this many distinct x values get a tick each.
constexpr size_t kMaxDataTicks = 12;

// Centre of the pixel row/column nearest 'p', so 1 px lines stay crisp in PNGs.
double Snap(double p) { return std::floor(p) + 0.5; }

Colour SeriesColour(int index) {
  return kSeriesColours[((index % kSeriesColourCount) + kSeriesColourCount) % kSeriesColourCount];
}

// A data value as a tick label: up to six significant digits, no trailing zeros.
std::string DataLabel(double x) { return absl::StrFormat("%.6g", x == 0.0 ? 0.0 : x); }

// A tick at a multiple of 'step' with as many decimals as the step needs.
std::string StepLabel(double x, double step) {
  if (std::abs(x) < 1e-9 * step) x = 0.0;
  const double a = std::abs(x);
  if (a >= 1e6 || (a > 0.0 && a < 1e-4)) return absl::StrFormat("%.3g", x);
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  return absl::StrFormat("%.*f", decimals, x);
}

// One axis' range; 'log' maps values through log10 first.
struct Scale {
  double lo = 0.0, hi = 1.0;  // in mapped units
  bool log = false;
  double Map(double x) const { return log ? std::log10(x) : x; }
  double Fraction(double x) const { return (Map(x) - lo) / (hi - lo); }
};

// The range of 'values' with 'pad' of its span either side (a unit either side when the span is
// zero, or a tenth of the value).
Scale FitScale(const std::vector<double>& values, bool log, double pad) {
  Scale s;
  s.log = log;
  double lo = 1e300, hi = -1e300;
  for (double v : values) {
    lo = std::min(lo, s.Map(v));
    hi = std::max(hi, s.Map(v));
  }
  if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double half = log ? 0.5 : (lo == 0.0 ? 1.0 : 0.1 * std::abs(lo));
    lo -= half;
    hi += half;
  }
  s.lo = lo - pad * (hi - lo);
  s.hi = hi + pad * (hi - lo);
  return s;
}

// The smallest 1-2-5 step that puts at most 'max_ticks' ticks over 'span'.
double NiceStep(double span, double max_ticks) {
  double scale = std::pow(10.0, std::floor(std::log10(span / std::max(max_ticks, 1.0))) - 1.0);
  for (;; scale *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (span / (m * scale) <= max_ticks) return m * scale;
    }
  }
}

// A tick: its value and label.
struct Tick {
  double at = 0.0;
  std::string label;
};

// Linear ticks at multiples of a 1-2-5 step inside the scale.
std::vector<Tick> LinearTicks(const Scale& s, double max_ticks) {
  const double step = NiceStep(s.hi - s.lo, max_ticks);
  std::vector<Tick> ticks;
  for (double k = std::ceil(s.lo / step - 1e-9); k * step <= s.hi + 1e-9 * step; k += 1.0) {
    ticks.push_back({k * step, StepLabel(k * step, step)});
  }
  return ticks;
}

// Log ticks: 1, 2 and 5 times powers of ten, or decades (every n-th) when those are too many.
std::vector<Tick> LogTicks(const Scale& s, double max_ticks) {
  const int first = static_cast<int>(std::floor(s.lo)), last = static_cast<int>(std::ceil(s.hi));
  auto inside = [&](double t) { return t >= s.lo - 1e-9 && t <= s.hi + 1e-9; };
  std::vector<Tick> ticks;
  for (int d = first; d <= last; ++d) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (inside(d + std::log10(m))) ticks.push_back({m * std::pow(10.0, d), ""});
    }
  }
  if (static_cast<double>(ticks.size()) > max_ticks) {
    ticks.clear();
    const int stride = static_cast<int>(std::ceil((last - first + 1) / std::max(max_ticks, 1.0)));
    for (int d = first; d <= last; ++d) {
      if (d % stride == 0 && inside(d)) ticks.push_back({std::pow(10.0, d), ""});
    }
  }
  for (Tick& t : ticks) t.label = DataLabel(t.at);
  return ticks;
}

// The x ticks: at the data's distinct x values when there are few, else 1-2-5 steps.
std::vector<Tick> XTicks(const std::set<double>& xs, const Scale& s, double max_ticks) {
  if (xs.size() <= kMaxDataTicks) {
    std::vector<Tick> ticks;
    for (double x : xs) ticks.push_back({x, DataLabel(x)});
    return ticks;
  }
  return s.log ? LogTicks(s, max_ticks) : LinearTicks(s, max_ticks);
}

// Maps data onto one panel's plot rectangle.
struct Axes {
  PixelRect plot;
  Scale x, y;
  double U(double v) const { return plot.left + x.Fraction(v) * plot.width; }
  double V(double v) const { return plot.bottom() - y.Fraction(v) * plot.height; }
};

// A panel's scales and ticks, computed before its place on the page is known.
struct PanelScales {
  Scale x, y;
  std::vector<Tick> x_ticks, y_ticks;
  double y_label_w = 0.0;  // widest y tick label, px
};

PanelScales FitPanel(Canvas& canvas, const LinePanel& panel, const std::vector<double>& all_x,
                     bool log_x, double tick_px, double y_max_ticks) {
  PanelScales p;
  std::vector<double> ys;
  for (const LineSeries& s : panel.series) ys.insert(ys.end(), s.y.begin(), s.y.end());
  p.x = FitScale(all_x, log_x, 0.04);
  p.y = FitScale(ys, false, 0.07);
  p.y_ticks = LinearTicks(p.y, y_max_ticks);
  p.x_ticks = XTicks(std::set<double>(all_x.begin(), all_x.end()), p.x, 8.0);
  for (const Tick& t : p.y_ticks)
    p.y_label_w = std::max(p.y_label_w, canvas.TextWidth(t.label, tick_px));
  return p;
}

// Grid, frame, ticks and tick labels (x labels that would overlap their left neighbour are
// left out) and the axis titles; 'label_w' is the room left of the frame for y tick labels.
void DrawFrame(Canvas& canvas, const Axes& axes, const PanelScales& scales, double f,
               double label_w, const std::string& x_title, const std::string& y_title) {
  const PixelRect& p = axes.plot;
  const double tick = 0.35 * f, tick_px = 0.9 * f;
  for (const Tick& t : scales.y_ticks) {
    const double v = Snap(axes.V(t.at));
    canvas.Line({p.left, v}, {p.right(), v}, kGridColour.WithAlpha(0.10), 1.0);
    canvas.Line({p.left - tick, v}, {p.left, v}, kMutedInkColour, 1.0);
    canvas.Text(t.label, {p.left - tick - 0.25 * f, v}, tick_px, kMutedInkColour,
                Canvas::HAlign::kRight, Canvas::VAlign::kMiddle);
  }
  double free_from = -1e300;
  for (const Tick& t : scales.x_ticks) {
    const double u = Snap(axes.U(t.at));
    canvas.Line({u, p.top}, {u, p.bottom()}, kGridColour.WithAlpha(0.07), 1.0);
    canvas.Line({u, p.bottom()}, {u, p.bottom() + tick}, kMutedInkColour, 1.0);
    const double half = 0.5 * canvas.TextWidth(t.label, tick_px);
    if (u - half < free_from) continue;
    canvas.Text(t.label, {u, p.bottom() + tick + 0.15 * f}, tick_px, kMutedInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
    free_from = u + half + 0.3 * f;
  }
  canvas.StrokeRect({Snap(p.left), Snap(p.top), std::round(p.width), std::round(p.height)},
                    kMutedInkColour, 1.0);
  if (!x_title.empty()) {
    const double size = canvas.FitTextSize(x_title, f, p.width);
    canvas.Text(x_title, {p.left + 0.5 * p.width, p.bottom() + 1.75 * f}, size, kInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
  }
  const double size = canvas.FitTextSize(y_title, f, p.height);
  canvas.Text(y_title, {p.left - label_w - tick - 1.3 * f, p.top + 0.5 * p.height}, size,
              kInkColour, Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, false, 0.5 * M_PI);
}

// One series: its line through the points sorted by x, then markers (filled for solid lines,
// hollow for dashed ones), edged in paper colour so crossings read.
void DrawSeries(Canvas& canvas, const Axes& axes, const LineSeries& s) {
  std::vector<size_t> order(s.x.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s.x[a] < s.x[b]; });
  std::vector<PixelPoint> points;
  for (size_t k : order) points.push_back({axes.U(s.x[k]), axes.V(s.y[k])});
  const double u = canvas.unit(), r = 3.4 * u;
  const Colour c = SeriesColour(s.colour);
  if (s.dashed) {
    canvas.Polyline(points, c, 2.0 * u, {7.0 * u, 4.0 * u});
  } else {
    canvas.Polyline(points, c, 2.0 * u);
  }
  // Markers on every point, or every n-th (and the last) when they would crowd.
  const double spacing = points.size() > 1 ? (points.back().u - points.front().u) /
                                                 static_cast<double>(points.size() - 1)
                                           : 1e9;
  const size_t stride =
      spacing >= 7.0 * u ? 1 : static_cast<size_t>(std::ceil(14.0 * u / std::max(spacing, 1e-6)));
  for (size_t k = 0; k < points.size(); ++k) {
    if (k % stride != 0 && k + 1 != points.size()) continue;
    const PixelPoint& p = points[k];
    canvas.Dot(p, r + 1.2 * u, kPaperColour);
    if (s.dashed) {
      canvas.Ring(p, r - 0.5 * u, c, 1.8 * u);
    } else {
      canvas.Dot(p, r, c);
    }
  }
}

// The distinct series labels over all panels, in order of first appearance.
std::vector<LegendEntry> LegendEntries(const std::vector<LinePanel>& panels) {
  std::vector<LegendEntry> entries;
  std::set<std::string> seen;
  for (const LinePanel& panel : panels) {
    for (const LineSeries& s : panel.series) {
      if (s.label.empty() || !seen.insert(s.label).second) continue;
      LegendEntry e;
      e.swatch = s.dashed ? LegendEntry::Swatch::kDashedLine : LegendEntry::Swatch::kLine;
      e.colour = SeriesColour(s.colour);
      e.label = s.label;
      e.width = 2.0;
      entries.push_back(e);
    }
  }
  return entries;
}

// The legend's rectangle, centred at 'top', in as few rows as the width allows.
PixelRect LegendRect(Canvas& canvas, const std::vector<LegendEntry>& legend, double width,
                     double top, double legend_px, int* columns) {
  double column_w = 0.0;
  for (const LegendEntry& e : legend) {
    column_w = std::max(column_w, canvas.TextWidth(e.label, legend_px) + 3.9 * legend_px);
  }
  *columns = static_cast<int>(legend.size());
  while (*columns > 1 && *columns * column_w + 1.6 * legend_px > 0.96 * width) {
    *columns = (*columns + 1) / 2;
  }
  const double legend_w = std::min(*columns * column_w + 1.6 * legend_px, 0.98 * width);
  return {0.5 * (width - legend_w), top, legend_w,
          LegendHeight(LegendRows(static_cast<int>(legend.size()), *columns), legend_px)};
}

// Columns of the panel grid: the count whose cells come closest to a 3:2 shape.
int GridColumns(size_t panels, double width, double height) {
  int best = 1;
  double best_score = 1e300;
  for (int cols = 1; cols <= static_cast<int>(panels); ++cols) {
    const double rows = std::ceil(static_cast<double>(panels) / cols);
    const double score = std::abs(std::log((width / cols) / (height / rows) / 1.5));
    if (score < best_score - 1e-9) best = cols, best_score = score;
  }
  return best;
}

// The title band, then the legend; returns the top of the panels.
double DrawHeader(Canvas& canvas, const std::vector<LinePanel>& panels,
                  const LineChartOptions& options, double f) {
  const double width = options.width_px;
  double top = 0.6 * f;
  if (!options.title.empty()) {
    const double size = canvas.FitTextSize(options.title, 1.3 * f, 0.95 * width, true);
    canvas.Text(options.title, {0.5 * width, top + 0.7 * f}, size, kInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, true);
    top += 2.0 * f;
  }
  const std::vector<LegendEntry> legend = LegendEntries(panels);
  if (legend.empty()) return top;
  const double legend_px = 0.9 * f;
  int columns = 1;
  const PixelRect rect = LegendRect(canvas, legend, width, top, legend_px, &columns);
  DrawLegend(canvas, rect, legend, columns, legend_px);
  return top + rect.height + 0.7 * f;
}

// The note band at the bottom ('band' px), aligned right; returns its height (0 without one).
double DrawNote(Canvas& canvas, const LineChartOptions& options, double f) {
  if (options.note.empty()) return 0.0;
  const double width = options.width_px, height = options.height_px, band = 2.0 * f;
  canvas.Line({0.0, Snap(height - band)}, {width, Snap(height - band)}, Rgb(0xe0e0e0), 1.0);
  const double size = canvas.FitTextSize(options.note, 0.85 * f, 0.96 * width);
  canvas.Text(options.note, {width - 1.4 * f, height - 0.5 * band}, size, kMutedInkColour,
              Canvas::HAlign::kRight, Canvas::VAlign::kMiddle);
  return band;
}

// The whole picture: title, legend, the panels in a grid, the note. Text sizes follow the image.
void DrawPicture(cairo_t* cr, const std::vector<LinePanel>& panels,
                 const LineChartOptions& options) {
  const double width = options.width_px, height = options.height_px;
  const double f = std::clamp(0.0155 * std::min(width, 1.7 * height), 6.0, 200.0);  // text px
  Canvas canvas(cr);
  canvas.set_unit(f / 15.5);
  canvas.FillRect({0.0, 0.0, width, height}, kPaperColour);
  const double top = DrawHeader(canvas, panels, options, f);
  const double bottom = height - DrawNote(canvas, options, f);
  const int cols = GridColumns(panels.size(), width, std::max(bottom - top, 1.0));
  const int rows = static_cast<int>((panels.size() + cols - 1) / cols);
  const double cell_w = width / cols, cell_h = std::max(bottom - top, 1.0) / rows;
  std::vector<double> all_x;
  for (const LinePanel& panel : panels) {
    for (const LineSeries& s : panel.series) all_x.insert(all_x.end(), s.x.begin(), s.x.end());
  }
  const double tick_px = 0.9 * f, bottom_px = 3.3 * f;
  for (int k = 0; k < static_cast<int>(panels.size()); ++k) {
    const double cell_left = (k % cols) * cell_w, cell_top = top + (k / cols) * cell_h;
    const double plot_h = std::max(cell_h - bottom_px - 0.3 * f, 1.0);
    const PanelScales scales = FitPanel(canvas, panels[k], all_x, options.log_x, tick_px,
                                        std::clamp(std::floor(plot_h / (2.6 * f)), 2.0, 10.0));
    const double label_w = std::max(scales.y_label_w, canvas.TextWidth("0.0", tick_px));
    const double left = cell_left + label_w + 2.95 * f;
    Axes axes;
    axes.plot = {left, cell_top + 0.3 * f, std::max(cell_left + cell_w - left - 1.4 * f, 1.0),
                 plot_h};
    axes.x = scales.x;
    axes.y = scales.y;
    DrawFrame(canvas, axes, scales, f, label_w, options.x_label, panels[k].y_label);
    cairo_save(cr);
    cairo_rectangle(cr, axes.plot.left, axes.plot.top, axes.plot.width, axes.plot.height);
    cairo_clip(cr);
    for (const LineSeries& s : panels[k].series) DrawSeries(canvas, axes, s);
    cairo_restore(cr);
  }
}

absl::Status CheckPanels(const std::vector<LinePanel>& panels, bool log_x) {
  if (panels.empty()) return absl::InvalidArgumentError("no panels to draw");
  for (const LinePanel& panel : panels) {
    size_t points = 0;
    for (const LineSeries& s : panel.series) {
      if (s.x.size() != s.y.size()) {
        return absl::InvalidArgumentError(absl::StrCat("series '", s.label, "' has ", s.x.size(),
                                                       " x values and ", s.y.size(), " y values"));
      }
      for (size_t k = 0; k < s.x.size(); ++k) {
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
          return absl::InvalidArgumentError(
              absl::StrCat("series '", s.label, "' of panel '", panel.y_label, "' has point ", k,
                           " not finite (", s.x[k], ", ", s.y[k], ")"));
        }
        if (log_x && s.x[k] <= 0.0) {
          return absl::InvalidArgumentError(absl::StrCat("series '", s.label, "' has x = ", s.x[k],
                                                         ", which a log x axis cannot show"));
        }
      }
      points += s.x.size();
    }
    if (points == 0) {
      return absl::InvalidArgumentError(absl::StrCat("panel '", panel.y_label, "' has no points"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status RenderLineChart(const std::string& path, const std::vector<LinePanel>& panels,
                             const LineChartOptions& options) {
  if (absl::StatusOr<ImageFormat> format = ImageFormatForPath(path); !format.ok()) {
    return format.status();
  }
  if (options.width_px < kMinLineChartPx || options.height_px < kMinLineChartPx ||
      options.width_px > kMaxImagePx || options.height_px > kMaxImagePx) {
    return absl::InvalidArgumentError(absl::StrCat("line chart size must be in [", kMinLineChartPx,
                                                   ", ", kMaxImagePx, "] px, got ",
                                                   options.width_px, " x ", options.height_px));
  }
  if (absl::Status s = CheckPanels(panels, options.log_x); !s.ok()) return s;
  return WriteCairoImage(path, options.width_px, options.height_px,
                         [&](cairo_t* cr) { DrawPicture(cr, panels, options); });
}

}  // namespace mirage::render
