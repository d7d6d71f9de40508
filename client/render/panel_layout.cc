#include "client/render/panel_layout.h"

#include <cmath>

#include "client/render/legend.h"

namespace mirage::render {

int TitleBandHeight(const RenderOptions& options) {
  if (options.title.empty()) return 0;
  return static_cast<int>(std::lround(0.06 * options.panel_px));
}

int ImageWidth(const RenderOptions& options, size_t panels) {
  return options.panel_px * static_cast<int>(panels);
}

int ImageHeight(const RenderOptions& options) {
  return options.panel_px + TitleBandHeight(options);
}

PanelLayout LayoutPanel(const RenderOptions& options, int index, int legend_rows) {
  const double side = options.panel_px;
  PanelLayout l;
  l.panel = {side * index, static_cast<double>(TitleBandHeight(options)), side, side};
  l.font_px = 0.0185 * side;
  l.caption_px = 0.024 * side;
  l.unit = side / 600.0;
  const double pad = 0.022 * side;
  const double left_margin = 0.075 * side;    // tick labels and the rotated x axis title
  const double bottom_margin = 0.065 * side;  // tick labels and the y axis title
  const double caption_height = 0.055 * side;
  const double legend_height = LegendHeight(legend_rows, l.font_px);

  l.caption = {l.panel.left + left_margin, l.panel.top, side - left_margin - pad, caption_height};
  l.legend = {l.panel.left + pad, l.panel.bottom() - pad - legend_height, side - 2.0 * pad,
              legend_height};
  const double plot_top = l.caption.bottom();
  const double plot_bottom = l.legend.top - bottom_margin;
  l.plot = {l.panel.left + left_margin, plot_top, side - left_margin - pad, plot_bottom - plot_top};
  return l;
}

}  // namespace mirage::render
