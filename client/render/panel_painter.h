#ifndef MIRAGE_CLIENT_RENDER_PANEL_PAINTER_H_
#define MIRAGE_CLIENT_RENDER_PANEL_PAINTER_H_

#include <string>
#include <vector>

#include "client/render/canvas.h"
#include "client/render/legend.h"
#include "client/render/panel_layout.h"
#include "client/render/scene_renderer.h"
#include "client/render/view_transform.h"

namespace mirage::render {

// What PaintPanel draws for 'panel', as legend entries (only elements the panel has).
std::vector<LegendEntry> PanelLegend(const HallucinationPanel& panel);

// The robot-frame region a panel shows: the sensor range around the mount, the footprint at
// every plan pose, the local goal arrow and the minimal set.
MetricBounds PanelBounds(const HallucinationPanel& panel);

// "Most constrained (LfH)" or "Minimal (HLSD)".
std::string TechniqueTitle(data::Technique technique);

// Draws one panel into 'layout': caption, the plot with its grid, axes, scale bar and data
// layers for the panel's technique, and the legend.
void PaintPanel(Canvas& canvas, const HallucinationPanel& panel, const PanelLayout& layout);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_PANEL_PAINTER_H_
