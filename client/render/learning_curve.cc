#include "client/render/learning_curve.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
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

using nn::EpochStats;

constexpr Colour kBestColour = Rgb(0x2ca02c);
constexpr Colour kBestTextColour = Rgb(0x1f7a1f);
constexpr Colour kLrColour = Rgb(0x9467bd);

// Centre of the pixel row/column nearest 'p', so 1 px lines stay crisp in PNGs.
double Snap(double p) { return std::floor(p) + 0.5; }

bool Drawable(double loss) { return std::isfinite(loss) && loss > 0.0; }

// 'x' to 'digits' significant digits without trailing zeros: plain ("0.0123") from 'sci_below'
// up to 1e5, otherwise as "5e-4" or "1.25e-6".
std::string Compact(double x, int digits, double sci_below) {
  if (!std::isfinite(x)) return "n/a";
  const double a = std::abs(x);
  if (a == 0.0 || (a >= sci_below && a < 1e5)) return absl::StrFormat("%.*g", digits, x);
  const std::string s = absl::StrFormat("%.*e", digits - 1, x);  // "1.50e-05"
  const size_t e = s.find('e');
  return absl::StrFormat("%.*ge%d", digits, std::atof(s.substr(0, e).c_str()),
                         std::atoi(s.c_str() + e + 1));
}

// "10⁻³": a power of ten with a superscript exponent.
std::string DecadeLabel(int exponent) {
  static constexpr const char* kDigits[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                            "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string s = exponent < 0 ? "10\u207b" : "10";
  for (char c : std::to_string(std::abs(exponent))) s += kDigits[c - '0'];
  return s;
}

// "42.5 s", "12 min 04 s", "2 h 05 min".
std::string Duration(double seconds) {
  if (seconds < 60.0) return absl::StrFormat("%.1f s", seconds);
  const long total = std::lround(std::min(seconds, 1e15));
  if (total < 3600) return absl::StrFormat("%d min %02d s", total / 60, total % 60);
  return absl::StrFormat("%d h %02d min", total / 3600, total % 3600 / 60);
}

// One tick of the log axis: at log10(loss) 'at', labelled (and gridded stronger) when major.
struct Tick {
  double at = 0.0;
  std::string label;
  bool major = false;
};

// Ticks over [lo, hi] (log10 of the loss, at least one decade): decades when two are in view
// (labels 1, 2, 5, 10, ... decades apart, at most about eight; minor ticks at 2..9 times each
// decade when few), else 1, 2 and 5 times powers of ten labelled and the other digits minor.
std::vector<Tick> LogTicks(double lo, double hi) {
  const int first = static_cast<int>(std::floor(lo)), last = static_cast<int>(std::ceil(hi));
  auto inside = [&](double t) { return t >= lo - 1e-9 && t <= hi + 1e-9; };
  std::vector<Tick> ticks;
  int decades = 0;
  for (int d = first; d <= last; ++d) decades += inside(d) ? 1 : 0;
  if (decades >= 2) {
    int stride = 1;  // decades from one label to the next
    for (int s : {1, 2, 5, 10, 20, 50, 100, 200, 500}) {
      stride = s;
      if (last - first <= 8 * s) break;
    }
    for (int d = first; d <= last; ++d) {
      const bool major = ((d % stride) + stride) % stride == 0;
      if (inside(d) && (major || last - first <= 40)) {
        ticks.push_back({static_cast<double>(d), major ? DecadeLabel(d) : "", major});
      }
      for (int m = 2; stride == 1 && last - first <= 8 && m <= 9; ++m) {
        if (inside(d + std::log10(m))) ticks.push_back({d + std::log10(m), "", false});
      }
    }
    return ticks;
  }
  for (int d = first - 1; d <= last; ++d) {
    for (int m = 1; m <= 9; ++m) {
      const double t = d + std::log10(m);
      const bool major = m == 1 || m == 2 || m == 5;
      if (inside(t))
        ticks.push_back({t, major ? Compact(m * std::pow(10.0, d), 1, 1e-3) : "", major});
    }
  }
  return ticks;
}

// The smallest 1-2-5 epoch step that puts at most 'max_ticks' ticks over 'span' epochs.
double EpochStep(double span, double max_ticks) {
  for (double scale = 1.0;; scale *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (span / (m * scale) <= max_ticks) return m * scale;
    }
  }
}

// Maps epochs and losses onto the plot rectangle (log10 scale for the loss).
struct Axes {
  PixelRect plot;
  double x0 = 0.0, x1 = 1.0;  // epochs at the left and right edges
  double y0 = 0.0, y1 = 1.0;  // log10 of the loss at the bottom and top edges
  double U(double epoch) const { return plot.left + (epoch - x0) / (x1 - x0) * plot.width; }
  double V(double log_loss) const {
    return plot.bottom() - (log_loss - y0) / (y1 - y0) * plot.height;
  }
  PixelPoint At(double epoch, double loss) const { return {U(epoch), V(std::log10(loss))}; }
};

// Everything the drawing needs about the history, computed once by Analyse.
struct Curve {
  const nn::TrainingHistory* history = nullptr;
  // The epoch of each entry: its 'epoch' field, or its position (1-based) when those fields
  // do not increase from 1.
  std::vector<double> x;
  int best = -1;                   // the entry of the kept weights; -1 when best_epoch names none
  std::vector<size_t> lr_changes;  // entries whose learning rate differs from the one before
};

Curve Analyse(const nn::TrainingHistory& history) {
  Curve c;
  c.history = &history;
  const std::vector<EpochStats>& e = history.epochs;
  bool increasing = true;
  for (size_t k = 0; k < e.size(); ++k) {
    increasing = increasing && e[k].epoch >= 1 && (k == 0 || e[k].epoch > e[k - 1].epoch);
    const double a = k > 0 ? e[k - 1].learning_rate : 0.0, b = e[k].learning_rate;
    if (k > 0 && std::isfinite(a) && std::isfinite(b) &&
        std::abs(a - b) > 1e-9 * std::max(std::abs(a), std::abs(b))) {
      c.lr_changes.push_back(k);
    }
  }
  for (size_t k = 0; k < e.size(); ++k) {
    c.x.push_back(increasing ? e[k].epoch : static_cast<double>(k + 1));
    if (history.best_epoch >= 1 && e[k].epoch == history.best_epoch && c.best < 0) {
      c.best = static_cast<int>(k);
    }
  }
  if (c.best < 0 && history.best_epoch >= 1 &&
      static_cast<size_t>(history.best_epoch) <= e.size()) {
    c.best = history.best_epoch - 1;
  }
  return c;
}

// A filled circle or square marker of radius 'r', edged in paper colour so crossings read.
void Marker(Canvas& canvas, PixelPoint p, double r, const Colour& c, bool square) {
  const double edge = 0.35 * r;
  if (!square) {
    canvas.Dot(p, r + edge, kPaperColour);
    canvas.Dot(p, r, c);
    return;
  }
  const double h = 0.88 * r;
  canvas.FillRect({p.u - h - edge, p.v - h - edge, 2.0 * (h + edge), 2.0 * (h + edge)},
                  kPaperColour);
  canvas.FillRect({p.u - h, p.v - h, 2.0 * h, 2.0 * h}, c);
}

// One loss series: a line through consecutive drawable losses (gaps where a loss is skipped)
// and markers on every point, or every n-th when they would crowd.
void DrawSeries(Canvas& canvas, const Axes& axes, const Curve& curve, double EpochStats::*loss,
                const Colour& colour, bool square) {
  const std::vector<EpochStats>& e = curve.history->epochs;
  const size_t n = e.size();
  const double spacing =
      n > 1 ? (axes.U(curve.x.back()) - axes.U(curve.x.front())) / static_cast<double>(n - 1) : 1e9;
  const size_t stride =
      spacing >= 7.0 ? 1 : static_cast<size_t>(std::ceil(14.0 / std::max(spacing, 1e-6)));
  const double u = canvas.unit();
  std::vector<PixelPoint> run;
  for (size_t k = 0; k <= n; ++k) {
    if (k < n && Drawable(e[k].*loss)) {
      run.push_back(axes.At(curve.x[k], e[k].*loss));
      continue;
    }
    canvas.Polyline(run, colour, 2.0 * u);
    run.clear();
  }
  const double r = (spacing >= 12.0 ? 3.4 : 2.6) * u;
  for (size_t k = 0; k < n; ++k) {
    if (!Drawable(e[k].*loss)) continue;
    const bool alone =
        (k == 0 || !Drawable(e[k - 1].*loss)) && (k + 1 == n || !Drawable(e[k + 1].*loss));
    if (k % stride == 0 || k + 1 == n || alone) {
      Marker(canvas, axes.At(curve.x[k], e[k].*loss), r, colour, square);
    }
  }
}

// A label on a paper-coloured box, its left end at 'left' and centred on 'v'.
void BoxedText(Canvas& canvas, const std::string& text, double left, double v, double size,
               const Colour& c, bool bold) {
  const double w = canvas.TextWidth(text, size, bold);
  canvas.FillRect({left - 0.3 * size, v - 0.75 * size, w + 0.6 * size, 1.5 * size},
                  kPaperColour.WithAlpha(0.9));
  canvas.Text(text, {left, v}, size, c, Canvas::HAlign::kLeft, Canvas::VAlign::kMiddle, bold);
}

// At each learning rate change: a triangle on the top edge, a dotted line down the plot and
// an "lr 5e-4" label where it fits. A schedule with many changes gets short ticks instead,
// and labels at least an eighth of the width apart.
void DrawLrChanges(Canvas& canvas, const Axes& axes, const Curve& curve, double f) {
  const PixelRect& p = axes.plot;
  const double u = canvas.unit();
  const bool dense = curve.lr_changes.size() > 12;
  double free_from = -1e300;  // labels may start right of this
  for (size_t k : curve.lr_changes) {
    const double at = Snap(axes.U(curve.x[k]));
    if (dense) {
      canvas.Line({at, p.top}, {at, p.top + 0.5 * f}, kLrColour, 1.0 * u);
    } else {
      canvas.Line({at, p.top}, {at, p.bottom()}, kLrColour.WithAlpha(0.7), 1.2 * u,
                  {1.0 * u, 3.0 * u});
      canvas.ArrowHead({at, p.top + 0.75 * f}, 0.0, 1.0, 0.75 * f, kLrColour);
    }
    const std::string label = "lr " + Compact(curve.history->epochs[k].learning_rate, 2, 1e-2);
    const double size = 0.8 * f, left = at + 0.45 * f;
    const double right = left + canvas.TextWidth(label, size);
    if (left < free_from || right > p.right() - 0.3 * f) continue;
    BoxedText(canvas, label, left, p.top + 2.3 * f, size, kLrColour, false);
    free_from = std::max(right + 0.8 * f, dense ? left + 0.125 * p.width : 0.0);
  }
}

// The dashed line at the kept epoch, a ring round its validation loss and its label.
void DrawBest(Canvas& canvas, const Axes& axes, const Curve& curve, double f) {
  const EpochStats& e = curve.history->epochs[static_cast<size_t>(curve.best)];
  const double x = curve.x[static_cast<size_t>(curve.best)], u = canvas.unit();
  const double at = Snap(axes.U(x));
  canvas.Line({at, axes.plot.top}, {at, axes.plot.bottom()}, kBestColour, 1.6 * u,
              {6.0 * u, 4.0 * u});
  if (Drawable(e.val_loss)) canvas.Ring(axes.At(x, e.val_loss), 7.0 * u, kBestColour, 2.0 * u);
  const std::string label =
      absl::StrCat("best: epoch ", curve.history->best_epoch, ", val ",
                   Drawable(e.val_loss) ? Compact(e.val_loss, 3, 1e-3) : "n/a");
  const double size = 0.85 * f, w = canvas.TextWidth(label, size, true);
  double left = at + 0.5 * f;
  if (left + w > axes.plot.right() - 0.4 * f) {
    left = std::max(at - 0.5 * f - w, axes.plot.left + 0.4 * f);
  }
  BoxedText(canvas, label, left, axes.plot.top + 0.9 * f, size, kBestTextColour, true);
}

// The legend rows: both curves, and the best-epoch and learning-rate marks when drawn.
std::vector<LegendEntry> LegendEntries(const Curve& curve) {
  auto entry = [](LegendEntry::Swatch swatch, const Colour& colour, const char* label,
                  double width) {
    LegendEntry e;
    e.swatch = swatch;
    e.colour = colour;
    e.label = label;
    e.width = width;
    return e;
  };
  std::vector<LegendEntry> entries = {
      entry(LegendEntry::Swatch::kLine, kTrainLossColour, "train loss", 2.0),
      entry(LegendEntry::Swatch::kLine, kValLossColour, "validation loss", 2.0)};
  if (curve.best >= 0) {
    entries.push_back(
        entry(LegendEntry::Swatch::kDashedLine, kBestColour, "best epoch (kept weights)", 1.6));
  }
  if (!curve.lr_changes.empty()) {
    entries.push_back(
        entry(LegendEntry::Swatch::kDashedLine, kLrColour, "learning rate change", 1.2));
  }
  return entries;
}

// Axis ranges for 'plot': the epochs with a little room either side; the drawable losses
// (at least one decade) with room below and, for the best-epoch and learning-rate labels,
// above. 'any' says whether there was a drawable loss.
Axes FitAxes(const Curve& curve, const PixelRect& plot, double f, bool* any) {
  Axes axes;
  axes.plot = plot;
  const double first = curve.x.front(), last = curve.x.back();
  const double pad = std::max(0.5, 0.015 * (last - first));
  axes.x0 = first - pad;
  axes.x1 = last + pad;
  double lo = 1e300, hi = -1e300;
  for (const EpochStats& e : curve.history->epochs) {
    for (double loss : {e.train_loss, e.val_loss}) {
      if (!Drawable(loss)) continue;
      lo = std::min(lo, std::log10(loss));
      hi = std::max(hi, std::log10(loss));
    }
  }
  *any = lo <= hi;
  if (!*any) lo = -2.0, hi = 0.0;
  if (hi - lo < 1.0) lo = 0.5 * (lo + hi) - 0.5, hi = lo + 1.0;
  const double band = (curve.lr_changes.empty() ? (curve.best >= 0 ? 1.9 : 0.6) : 3.3) * f;
  const double below = 0.05 * plot.height;
  const double data_px = std::max(plot.height - band - below, 0.2 * plot.height);
  const double per_px = (hi - lo) / data_px;
  axes.y0 = lo - below * per_px;
  axes.y1 = hi + (plot.height - data_px - below) * per_px;
  return axes;
}

// Grid, frame, ticks, tick labels ('label_w' wide on the left) and axis titles.
void DrawFrame(Canvas& canvas, const Axes& axes, double f, double label_w) {
  const PixelRect& p = axes.plot;
  const double tick = 0.35 * f, tick_px = 0.9 * f;
  for (const Tick& t : LogTicks(axes.y0, axes.y1)) {
    const double v = Snap(axes.V(t.at));
    canvas.Line({p.left, v}, {p.right(), v}, kGridColour.WithAlpha(t.major ? 0.10 : 0.045), 1.0);
    canvas.Line({p.left - (t.major ? tick : 0.6 * tick), v}, {p.left, v}, kMutedInkColour, 1.0);
    canvas.Text(t.label, {p.left - tick - 0.25 * f, v}, tick_px, kMutedInkColour,
                Canvas::HAlign::kRight, Canvas::VAlign::kMiddle);
  }
  // Epoch ticks at multiples of a 1-2-5 step, spaced for their widest label.
  const double last = std::floor(axes.x1);
  const double room = canvas.TextWidth(absl::StrCat(static_cast<long>(last)), tick_px) + 2.5 * f;
  const double step =
      EpochStep(axes.x1 - axes.x0, std::clamp(std::floor(p.width / room), 1.0, 12.0));
  for (double x = std::max(std::ceil(axes.x0 / step), 1.0) * step; x <= axes.x1; x += step) {
    const double u = Snap(axes.U(x));
    canvas.Line({u, p.top}, {u, p.bottom()}, kGridColour.WithAlpha(0.07), 1.0);
    canvas.Line({u, p.bottom()}, {u, p.bottom() + tick}, kMutedInkColour, 1.0);
    canvas.Text(absl::StrCat(static_cast<long>(x)), {u, p.bottom() + tick + 0.15 * f}, tick_px,
                kMutedInkColour, Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
  }
  canvas.StrokeRect({Snap(p.left), Snap(p.top), std::round(p.width), std::round(p.height)},
                    kMutedInkColour, 1.0);
  canvas.Text("epoch", {p.left + 0.5 * p.width, p.bottom() + 1.75 * f}, f, kInkColour,
              Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
  canvas.Text("loss (MSE, log scale)", {p.left - label_w - tick - 1.3 * f, p.top + 0.5 * p.height},
              f, kInkColour, Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, false, 0.5 * M_PI);
}

// The footer band of 'band' px: total training time on the left, how training ended on the
// right, aligned with the plot's edges.
void DrawFooter(Canvas& canvas, const Curve& curve, const PixelRect& plot, double width,
                double height, double band, double f) {
  const nn::TrainingHistory& history = *curve.history;
  double seconds = 0.0;
  for (const EpochStats& e : history.epochs) {
    if (std::isfinite(e.seconds) && e.seconds > 0.0) seconds += e.seconds;
  }
  const size_t n = history.epochs.size();
  const std::string time =
      absl::StrCat("training time ", Duration(seconds), " over ", n, n == 1 ? " epoch" : " epochs");
  std::string ending =
      history.stopped_early
          ? absl::StrCat("stopped early after epoch ", static_cast<long>(curve.x.back()))
          : absl::StrCat("ran all ", n, n == 1 ? " epoch" : " epochs", " (no early stop)");
  if (curve.best >= 0) absl::StrAppend(&ending, "; weights of epoch ", history.best_epoch, " kept");
  const double v = height - 0.5 * band, size = 0.85 * f;
  canvas.Line({0.0, Snap(height - band)}, {width, Snap(height - band)}, Rgb(0xe0e0e0), 1.0);
  canvas.Text(time, {plot.left, v}, size, kMutedInkColour, Canvas::HAlign::kLeft,
              Canvas::VAlign::kMiddle);
  canvas.Text(ending, {plot.right(), v}, size, kMutedInkColour, Canvas::HAlign::kRight,
              Canvas::VAlign::kMiddle);
}

// The whole picture, top to bottom: title, legend, plot, footer. Text sizes follow the image.
void DrawPicture(cairo_t* cr, const Curve& curve, const LearningCurveOptions& options) {
  const double width = options.width_px, height = options.height_px;
  const double f = std::clamp(0.0155 * std::min(width, 1.7 * height), 6.0, 200.0);  // text px
  Canvas canvas(cr);
  canvas.set_unit(f / 15.5);
  canvas.FillRect({0.0, 0.0, width, height}, kPaperColour);
  double top = 0.6 * f;
  if (!options.title.empty()) {
    const double size = canvas.FitTextSize(options.title, 1.3 * f, 0.95 * width, true);
    canvas.Text(options.title, {0.5 * width, top + 0.7 * f}, size, kInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, true);
    top += 2.0 * f;
  }
  // The legend in as few rows as the width allows, centred.
  const std::vector<LegendEntry> legend = LegendEntries(curve);
  const double legend_px = 0.9 * f;
  double column_w = 0.0;
  for (const LegendEntry& e : legend) {
    column_w = std::max(column_w, canvas.TextWidth(e.label, legend_px) + 3.9 * legend_px);
  }
  int columns = static_cast<int>(legend.size());
  while (columns > 1 && columns * column_w + 1.6 * legend_px > 0.96 * width) {
    columns = (columns + 1) / 2;
  }
  const double legend_w = columns * column_w + 1.6 * legend_px;
  const PixelRect legend_rect{
      0.5 * (width - legend_w), top, legend_w,
      LegendHeight(LegendRows(static_cast<int>(legend.size()), columns), legend_px)};
  top += legend_rect.height + 0.7 * f;

  const double label_w =
      std::max(canvas.TextWidth(DecadeLabel(-10), 0.9 * f), canvas.TextWidth("0.005", 0.9 * f));
  const double left = label_w + 2.95 * f, footer = 2.2 * f;
  const PixelRect plot{left, top, std::max(width - left - 1.4 * f, 1.0),
                       std::max(height - footer - 3.3 * f - top, 1.0)};
  bool any = false;
  const Axes axes = FitAxes(curve, plot, f, &any);
  DrawFrame(canvas, axes, f, label_w);
  cairo_save(cr);
  cairo_rectangle(cr, plot.left, plot.top, plot.width, plot.height);
  cairo_clip(cr);
  if (!curve.lr_changes.empty()) DrawLrChanges(canvas, axes, curve, f);
  if (curve.best >= 0) DrawBest(canvas, axes, curve, f);
  DrawSeries(canvas, axes, curve, &EpochStats::train_loss, kTrainLossColour, false);
  DrawSeries(canvas, axes, curve, &EpochStats::val_loss, kValLossColour, true);
  if (!any) {
    canvas.Text("no finite positive losses to draw",
                {plot.left + 0.5 * plot.width, plot.top + 0.5 * plot.height}, f, kMutedInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle);
  }
  cairo_restore(cr);
  DrawLegend(canvas, legend_rect, legend, columns, legend_px);
  DrawFooter(canvas, curve, plot, width, height, footer, f);
}

}  // namespace

absl::Status RenderLearningCurve(const std::string& path, const nn::TrainingHistory& history,
                                 const LearningCurveOptions& options) {
  if (absl::StatusOr<ImageFormat> format = ImageFormatForPath(path); !format.ok()) {
    return format.status();
  }
  if (history.epochs.empty()) return absl::InvalidArgumentError("no epochs to draw");
  if (options.width_px < 1 || options.height_px < 1 || options.width_px > kMaxImagePx ||
      options.height_px > kMaxImagePx) {
    return absl::InvalidArgumentError(absl::StrCat("learning curve size must be in [1, ",
                                                   kMaxImagePx, "] px, got ", options.width_px,
                                                   " x ", options.height_px));
  }
  const Curve curve = Analyse(history);
  return WriteCairoImage(path, options.width_px, options.height_px,
                         [&](cairo_t* cr) { DrawPicture(cr, curve, options); });
}

}  // namespace mirage::render
