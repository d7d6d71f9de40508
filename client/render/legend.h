#ifndef MIRAGE_CLIENT_RENDER_LEGEND_H_
#define MIRAGE_CLIENT_RENDER_LEGEND_H_

#include <string>
#include <vector>

#include "client/render/canvas.h"
#include "client/render/style.h"
#include "client/render/view_transform.h"

namespace mirage::render {

// One row of a legend: a small sample of how an element is drawn, and its name.
struct LegendEntry {
  enum class Swatch {
    kLine,        // a line of 'width' px in 'colour'
    kDashedLine,  // the same, dashed
    kArrow,       // a line with an arrowhead
    kArea,        // a filled box in 'colour', edged in 'edge' when edge_width > 0
    kMarker,      // one filled dot, ringed in white
    kDot,         // a row of filled dots
    kHollowDot,   // a row of rings
    kDots,        // one dot in each of 'colours'
  };
  Swatch swatch = Swatch::kLine;
  Colour colour;
  std::string label;
  double width = 2.0;
  Colour edge;
  double edge_width = 0.0;
  std::vector<Colour> colours;
};

// Pixel height of a legend of 'rows' rows with labels of 'font_px' pixels.
double LegendHeight(int rows, double font_px);

// Rows needed for 'count' entries in 'columns' columns.
int LegendRows(int count, int columns);

// Draws a framed legend filling 'rect', the entries column by column (top to bottom, then
// left to right). Labels too wide for their column are drawn smaller.
void DrawLegend(Canvas& canvas, const PixelRect& rect, const std::vector<LegendEntry>& entries,
                int columns, double font_px);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_LEGEND_H_
