#ifndef MIRAGE_CLIENT_RENDER_SCENE_RENDERER_H_
#define MIRAGE_CLIENT_RENDER_SCENE_RENDERER_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/data/sample_set.h"
#include "core/geometry/footprint.h"
#include "core/geometry/lidar_spec.h"
#include "core/hallucination/hallucinator.h"
#include "core/hallucination/plan_window.h"

namespace mirage::render {

// One hallucinated sample to draw, everything in the robot frame at c_t.
struct HallucinationPanel {
  data::Technique technique = data::Technique::kMostConstrained;
  geometry::LidarSpec lidar;  // range_max is the clip range
  geometry::Footprint footprint;
  hallucination::Plan plan;
  hallucination::HallucinatedScan scan;           // swept footprint, exits, minimal set, max
  std::vector<std::vector<float>> sampled_scans;  // minimal technique: augmented scans
  geometry::Vec2 local_goal;                      // unit vector, robot frame
  std::string caption;                            // e.g. "sample 120 of d0.4 (t = 4.80 s)"
};

// Picture settings. The image holds the panels side by side, each panel_px square, under a
// title band of 6% of panel_px when there is a title.
struct RenderOptions {
  int panel_px = 900;
  std::string title;
};

// Draws the panels to 'path': PNG when it ends in ".png", SVG when it ends in ".svg", else
// InvalidArgument. Each panel shows: the hallucinated obstacle region (most constrained:
// everything outside the swept footprint within range; minimal: the walls and points), the
// swept footprint, footprint outlines along the plan, the plan, the sensor and the local goal,
// the scan as end points (and for the minimal technique the min and max envelopes and the
// sampled scans), with a legend, a 1 m scale bar, axes and a caption. Written atomically.
absl::Status RenderHallucination(const std::string& path,
                                 const std::vector<HallucinationPanel>& panels,
                                 const RenderOptions& options);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_SCENE_RENDERER_H_
