#ifndef MIRAGE_CLIENT_RENDER_PANEL_LAYOUT_H_
#define MIRAGE_CLIENT_RENDER_PANEL_LAYOUT_H_

#include <cstddef>

#include "client/render/scene_renderer.h"
#include "client/render/view_transform.h"

namespace mirage::render {

// Legends are laid out in this many columns under each plot.
inline constexpr int kLegendColumns = 3;

// Where the parts of one panel go, pixels. From top to bottom a panel holds the caption band,
// the framed plot (tick labels to its left and below it), and the legend.
struct PanelLayout {
  PixelRect panel;    // the whole panel_px square
  PixelRect caption;  // technique name and caption
  PixelRect plot;     // the metric view
  PixelRect legend;
  double font_px = 12.0;     // tick labels and legend text
  double caption_px = 16.0;  // caption text
  double unit = 1.0;         // mark size unit (Canvas::unit): panel_px / 600
};

// Height of the band that holds the title above the panels: 0 without a title.
int TitleBandHeight(const RenderOptions& options);
// Image size in pixels (SVG: points) for 'panels' panels side by side under the title band.
int ImageWidth(const RenderOptions& options, size_t panels);
int ImageHeight(const RenderOptions& options);

// Layout of panel 'index' (0 = leftmost) with a legend of 'legend_rows' rows. Give every panel
// of one picture the same row count, so their plots have the same size.
PanelLayout LayoutPanel(const RenderOptions& options, int index, int legend_rows);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_PANEL_LAYOUT_H_
