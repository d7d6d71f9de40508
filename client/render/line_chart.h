#ifndef MIRAGE_CLIENT_RENDER_LINE_CHART_H_
#define MIRAGE_CLIENT_RENDER_LINE_CHART_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/render/style.h"

namespace mirage::render {

// The series colours, in matplotlib's tab10 order (the learning curve's train and validation
// colours come first).
inline constexpr Colour kSeriesColours[] = {
    Rgb(0x1f77b4), Rgb(0xff7f0e), Rgb(0x2ca02c), Rgb(0xd62728), Rgb(0x9467bd),
    Rgb(0x8c564b), Rgb(0xe377c2), Rgb(0x7f7f7f), Rgb(0xbcbd22), Rgb(0x17becf)};
inline constexpr int kSeriesColourCount = 10;

// The smallest picture side the line chart accepts, pixels.
inline constexpr int kMinLineChartPx = 100;

// One polyline: its points (drawn sorted by x, each with a marker), its legend label, its
// colour (an index into kSeriesColours, taken modulo their count) and whether it is dashed
// (dashed lines get hollow markers).
struct LineSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  int colour = 0;
  bool dashed = false;
};

// One panel: its own y axis, titled 'y_label', and its series.
struct LinePanel {
  std::string y_label;
  std::vector<LineSeries> series;
};

// Picture settings: the image size in pixels (SVG: points), the title above the panels and
// the note below them (when not empty), the x axis title of every panel and whether x is on
// a log scale.
struct LineChartOptions {
  int width_px = 1000;
  int height_px = 600;
  std::string title;
  std::string x_label;
  std::string note;
  bool log_x = false;
};

// Draws the panels (in a grid whose cells come closest to 3:2, so two panels of a 1000 x 600
// picture sit side by side and those of a tall one are stacked) with one legend above them (the
// distinct series labels, in order of first appearance) to 'path': PNG for ".png", SVG for ".svg".
// Linear y axes; x ticks at the data's x values when there are at most 12 distinct ones, else at
// 1-2-5 steps. Written atomically. InvalidArgument for no panels, a panel without points, x and y
// of different lengths, non-finite values, x <= 0 with log_x, an unknown extension or sizes outside
// [kMinLineChartPx, kMaxImagePx].
absl::Status RenderLineChart(const std::string& path, const std::vector<LinePanel>& panels,
                             const LineChartOptions& options);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_LINE_CHART_H_
