#ifndef MIRAGE_CLIENT_RENDER_PLOT_FRAME_H_
#define MIRAGE_CLIENT_RENDER_PLOT_FRAME_H_

#include "client/render/canvas.h"
#include "client/render/view_transform.h"

namespace mirage::render {

// The metric furniture around a robot-frame view: grid, frame and ticks, scale bar and a
// small x/y axis key. 'font_px' is the tick label height; everything is clipped to or placed
// around view.rect().

// Grid lines every 'step_m' metres (whole metres a little stronger) over the whole rectangle.
void DrawGrid(Canvas& canvas, const ViewTransform& view, double step_m);
// The frame, tick marks and labels (x up the left edge, y along the bottom, both in metres)
// and the axis titles.
void DrawAxes(Canvas& canvas, const ViewTransform& view, double font_px);
// A 1 m scale bar with its label, in the bottom-right corner inside the frame.
void DrawScaleBar(Canvas& canvas, const ViewTransform& view, double font_px);
// The robot-frame axis key (x up, y left), in the top-right corner inside the frame.
void DrawAxisKey(Canvas& canvas, const ViewTransform& view, double font_px);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_PLOT_FRAME_H_
