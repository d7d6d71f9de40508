#include "client/render/panel_painter.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "client/render/plot_frame.h"
#include "client/render/scene_layers.h"
#include "client/render/style.h"

namespace mirage::render {
namespace {

using Swatch = LegendEntry::Swatch;

constexpr double kViewMarginM = 0.25;
constexpr double kGridStepM = 0.5;

LegendEntry Entry(Swatch swatch, const Colour& colour, std::string label, double width = 2.0) {
  LegendEntry e;
  e.swatch = swatch;
  e.colour = colour;
  e.label = std::move(label);
  e.width = width;
  return e;
}

bool HasReturnless(const std::vector<float>& ranges, double range_max) {
  return std::any_of(ranges.begin(), ranges.end(),
                     [&](float r) { return IsNoReturn(r, range_max); });
}

}  // namespace

std::string TechniqueTitle(data::Technique technique) {
  return technique == data::Technique::kMinimal ? "Minimal (HLSD)" : "Most constrained (LfH)";
}

std::vector<LegendEntry> PanelLegend(const HallucinationPanel& panel) {
  const bool minimal = panel.technique == data::Technique::kMinimal;
  std::vector<LegendEntry> entries;
  if (!minimal) {
    entries.push_back(Entry(Swatch::kArea, kObstacleColour, "hallucinated obstacles"));
  }
  LegendEntry swept = Entry(Swatch::kArea, kSweptFillColour,
                            minimal ? "swept footprint" : "swept footprint (C*free)");
  swept.edge = kSweptEdgeColour;
  swept.edge_width = 1.2;
  entries.push_back(swept);
  entries.push_back(Entry(Swatch::kLine, kFootprintColour,
                          absl::StrCat("footprint, every ", kFootprintEvery, "th pose"), 1.0));
  entries.push_back(Entry(Swatch::kArrow, kPlanColour, "plan c_t \u2026 c_t+H", 3.0));
  LegendEntry robot = Entry(Swatch::kArea, kInkColour.WithAlpha(0.06), "robot at c_t");
  robot.edge = kInkColour;
  robot.edge_width = 2.0;
  entries.push_back(robot);
  entries.push_back(Entry(Swatch::kMarker, kInkColour, "LiDAR"));
  entries.push_back(Entry(Swatch::kArrow, kGoalColour,
                          absl::StrCat("local goal (", kLocalGoalArrowM, " m)"), 2.5));
  entries.push_back(Entry(Swatch::kDashedLine, kRangeColour, "range max / field of view", 1.0));
  const std::vector<float>& exit = panel.scan.exits.exit;
  bool returnless = HasReturnless(exit, panel.lidar.range_max);
  if (!minimal) {
    if (!exit.empty()) {
      entries.push_back(Entry(Swatch::kDot, kScanColour, "scan end point"));
      entries.push_back(Entry(Swatch::kLine, kScanColour.WithAlpha(0.3),
                              absl::StrCat("beam (every ", kRayEvery, "th)"), 1.0));
    }
  } else {
    if (!panel.scan.minimal.walls.empty()) {
      entries.push_back(Entry(Swatch::kLine, kInkColour, "minimal set: walls", 3.5));
    }
    if (!panel.scan.minimal.points.empty()) {
      entries.push_back(Entry(Swatch::kDot, kInkColour, "minimal set: points"));
    }
    if (!exit.empty()) entries.push_back(Entry(Swatch::kLine, kScanColour, "min range"));
    if (!panel.scan.max_range.empty()) {
      entries.push_back(Entry(Swatch::kLine, kMaxRangeColour, "max range"));
      entries.push_back(
          Entry(Swatch::kDashedLine, kMaxRangeColour.WithAlpha(0.45), "envelope, no return", 1.5));
    }
    if (!panel.sampled_scans.empty()) {
      LegendEntry samples = Entry(Swatch::kDots, kSampleColours[0],
                                  absl::StrCat("sampled scans (", panel.sampled_scans.size(), ")"));
      const size_t n = std::min<size_t>(panel.sampled_scans.size(), kSampleColourCount);
      samples.colours.assign(kSampleColours, kSampleColours + n);
      entries.push_back(samples);
      for (const std::vector<float>& s : panel.sampled_scans) {
        returnless = returnless || HasReturnless(s, panel.lidar.range_max);
      }
    }
  }
  if (returnless && (!minimal || !panel.sampled_scans.empty())) {
    entries.push_back(Entry(Swatch::kHollowDot, minimal ? kSampleColours[0] : kScanColour,
                            minimal ? "no return (outside circle)" : "no return (range max)"));
  }
  return entries;
}

MetricBounds PanelBounds(const HallucinationPanel& panel) {
  MetricBounds b;
  b.Include(panel.lidar.mount.Position(), panel.lidar.range_max);
  b.Include({0.0, 0.0});
  for (const geometry::Pose2& pose : panel.plan.poses) {
    const geometry::OrientedBox box = panel.footprint.At(pose);
    for (int k = 0; k < 4; ++k) b.Include(box.Corner(k));
  }
  const double goal = panel.local_goal.Norm();
  if (goal > 1e-9) b.Include(panel.local_goal * (kLocalGoalArrowM / goal));
  for (const geometry::Segment& wall : panel.scan.minimal.walls) {
    b.Include(wall.a);
    b.Include(wall.b);
  }
  for (const geometry::Circle& point : panel.scan.minimal.points) {
    b.Include(point.centre, point.radius);
  }
  return b;
}

void PaintPanel(Canvas& canvas, const HallucinationPanel& panel, const PanelLayout& layout) {
  const bool minimal = panel.technique == data::Technique::kMinimal;
  const ViewTransform view(PanelBounds(panel), kViewMarginM, layout.plot);
  const PixelRect& plot = layout.plot;
  cairo_t* cr = canvas.cr();
  canvas.set_unit(layout.unit);

  // Caption: the technique in bold, then the panel's own caption.
  const std::string technique = TechniqueTitle(panel.technique);
  const std::string caption = panel.caption.empty() ? "" : "   " + panel.caption;
  const double text_v = layout.caption.top + 0.55 * layout.caption.height;
  double size = layout.caption_px;
  const double full = canvas.TextWidth(technique, size, true) + canvas.TextWidth(caption, size);
  if (full > layout.caption.width) size *= std::max(layout.caption.width / full, 0.5);
  canvas.Text(technique, {layout.caption.left, text_v}, size, kInkColour, Canvas::HAlign::kLeft,
              Canvas::VAlign::kMiddle, true);
  canvas.Text(caption, {layout.caption.left + canvas.TextWidth(technique, size, true), text_v},
              size, kMutedInkColour, Canvas::HAlign::kLeft, Canvas::VAlign::kMiddle);

  // Data layers, back to front, clipped to the plot.
  cairo_save(cr);
  cairo_rectangle(cr, plot.left, plot.top, plot.width, plot.height);
  cairo_clip(cr);
  canvas.FillRect(plot, kPaperColour);
  if (!minimal) DrawObstacleDisc(canvas, view, panel);
  DrawSweptFootprint(canvas, view, panel);
  DrawGrid(canvas, view, kGridStepM);
  DrawSensorRange(canvas, view, panel);
  DrawFootprintsAlongPlan(canvas, view, panel);
  if (minimal) {
    DrawEnvelopes(canvas, view, panel);
    DrawSampledScans(canvas, view, panel);
    DrawMinimalSet(canvas, view, panel);
  } else {
    DrawScan(canvas, view, panel);
  }
  DrawLocalGoal(canvas, view, panel);
  DrawPlan(canvas, view, panel);
  DrawRobotAndSensor(canvas, view, panel);
  DrawScaleBar(canvas, view, layout.font_px);
  DrawAxisKey(canvas, view, layout.font_px);
  cairo_restore(cr);

  DrawAxes(canvas, view, layout.font_px);
  DrawLegend(canvas, layout.legend, PanelLegend(panel), kLegendColumns, layout.font_px);
}

}  // namespace mirage::render
