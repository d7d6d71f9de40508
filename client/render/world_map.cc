#include "client/render/world_map.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/render/canvas.h"
#include "client/render/image_file.h"
#include "client/render/legend.h"
#include "client/render/view_transform.h"

namespace mirage::render {
namespace {

constexpr Colour kCylinderColour = Rgb(0x6f6f6f);
constexpr double kMarginM = 0.3;        // metres of map around everything drawn
constexpr double kTrajectoryReach = 3;  // metres beyond the world a trajectory may widen the map
constexpr int kMaxCaptionLines = 24;

// The world frame on the page: +y to the right, +x down (a proper rotation of the usual view,
// so the robot drives left to right).
struct MapView {
  PixelRect rect;
  double x_min = 0.0, y_min = 0.0;  // world coordinates at the top-left corner
  double scale = 1.0;               // pixels per metre
  PixelPoint operator()(geometry::Vec2 p) const {
    return {rect.left + (p.y - y_min) * scale, rect.top + (p.x - x_min) * scale};
  }
};

// World-frame bounds (MetricBounds' x and y are the world's here).
MetricBounds WorldBounds(const sim::BarnWorld& world, const std::vector<WorldMapRun>& runs,
                         double box_radius) {
  MetricBounds b;
  for (const geometry::Circle& c : world.obstacles) b.Include(c.centre, c.radius);
  b.Include(world.start.Position(), box_radius);
  b.Include(world.goal, world.goal_tolerance);
  MetricBounds reach = b;
  reach.x_min -= kTrajectoryReach, reach.x_max += kTrajectoryReach;
  reach.y_min -= kTrajectoryReach, reach.y_max += kTrajectoryReach;
  for (const WorldMapRun& run : runs) {
    for (const sim::TrajectoryPoint& p : run.result->trajectory) {
      b.Include(
          {std::clamp(p.x, reach.x_min, reach.x_max), std::clamp(p.y, reach.y_min, reach.y_max)},
          box_radius);
    }
  }
  if (b.empty()) b.Include({0.0, 0.0}, 1.0);
  b.x_min -= kMarginM, b.x_max += kMarginM, b.y_min -= kMarginM, b.y_max += kMarginM;
  return b;
}

const Colour& OutcomeColour(const sim::EpisodeResult& r) {
  if (r.success) return kSuccessColour;
  if (r.collision) return kCollisionColour;
  return kTimeoutColour;
}

std::string Caption(const WorldMapRun& run) {
  const sim::EpisodeResult& r = *run.result;
  if (r.success) {
    return absl::StrFormat("%s: success in %.2f s, score %.3f (4-8 clip %.3f)", run.label, r.time,
                           r.score, r.score_4_8);
  }
  if (r.collision) return absl::StrFormat("%s: collision at %.2f s", run.label, r.time);
  if (r.timeout) return absl::StrFormat("%s: timeout (%.1f s on the timer)", run.label, r.time);
  return absl::StrFormat("%s: unfinished at %.2f s", run.label, r.time);
}

// The robot's outline at 'pose', part by part.
void DrawOutline(Canvas& canvas, const MapView& view, const sim::RobotOutline& outline,
                 const geometry::Pose2& pose, const Colour& fill, const Colour& edge,
                 double width) {
  for (const sim::OutlinePart& part : outline.parts) {
    const geometry::OrientedBox b = part.At(pose);
    std::vector<PixelPoint> corners;
    for (int k = 0; k < 4; ++k) corners.push_back(view(b.Corner(k)));
    canvas.Polygon(corners, fill, edge, width);
  }
}

// A dashed circle of 'radius' pixels.
void DashedRing(Canvas& canvas, PixelPoint centre, double radius, const Colour& c, double width,
                double dash) {
  canvas.SetColour(c);
  canvas.SetLine(width, {dash, 0.6 * dash});
  cairo_new_sub_path(canvas.cr());
  cairo_arc(canvas.cr(), centre.u, centre.v, radius, 0.0, 2.0 * M_PI);
  cairo_stroke(canvas.cr());
  canvas.SetLine(width);
}

// Grid every metre, the frame, and metre labels: y along the bottom, x down the left side.
void DrawMapFrame(Canvas& canvas, const MapView& view, const MetricBounds& b, double f) {
  const PixelRect& r = view.rect;
  const double tick = 0.35 * f;
  for (double y = std::ceil(b.y_min); y <= b.y_max; y += 1.0) {
    const double u = std::floor(view({b.x_min, y}).u) + 0.5;
    canvas.Line({u, r.top}, {u, r.bottom()}, kGridColour, 1.0);
    canvas.Line({u, r.bottom()}, {u, r.bottom() + tick}, kMutedInkColour, 1.0);
    canvas.Text(absl::StrFormat("%.0f", y + 0.0), {u, r.bottom() + tick + 0.15 * f}, 0.85 * f,
                kMutedInkColour, Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
  }
  for (double x = std::ceil(b.x_min); x <= b.x_max; x += 1.0) {
    const double v = std::floor(view({x, b.y_min}).v) + 0.5;
    canvas.Line({r.left, v}, {r.right(), v}, kGridColour, 1.0);
    canvas.Line({r.left - tick, v}, {r.left, v}, kMutedInkColour, 1.0);
    canvas.Text(absl::StrFormat("%.0f", x + 0.0), {r.left - tick - 0.25 * f, v}, 0.85 * f,
                kMutedInkColour, Canvas::HAlign::kRight, Canvas::VAlign::kMiddle);
  }
  canvas.StrokeRect(r, kMutedInkColour, 1.0);
  canvas.Text("y (m, world frame)", {r.left + 0.5 * r.width, r.bottom() + 1.6 * f}, 0.9 * f,
              kInkColour, Canvas::HAlign::kCentre, Canvas::VAlign::kTop);
  canvas.Text("x (m)", {r.left - 2.6 * f, r.top + 0.5 * r.height}, 0.9 * f, kInkColour,
              Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, false, 0.5 * M_PI);
}

// Each run's path (points closer than half a pixel merged) and its end marker.
void DrawRun(Canvas& canvas, const MapView& view, const WorldMapRun& run,
             const sim::RobotOutline& outline) {
  const sim::EpisodeResult& r = *run.result;
  if (r.trajectory.empty()) return;
  const Colour& c = OutcomeColour(r);
  const double u = canvas.unit();
  std::vector<PixelPoint> points;
  points.reserve(r.trajectory.size());
  for (const sim::TrajectoryPoint& p : r.trajectory) {
    const PixelPoint q = view({p.x, p.y});
    if (!points.empty() && std::hypot(q.u - points.back().u, q.v - points.back().v) < 0.5) {
      continue;
    }
    points.push_back(q);
  }
  const PixelPoint end = view({r.trajectory.back().x, r.trajectory.back().y});
  if (points.size() == 1 || std::hypot(end.u - points.back().u, end.v - points.back().v) > 0.0) {
    points.push_back(end);
  }
  canvas.Polyline(points, c.WithAlpha(0.85), 2.0 * u);
  const sim::TrajectoryPoint& last = r.trajectory.back();
  if (r.collision) {
    DrawOutline(canvas, view, outline, {last.x, last.y, last.yaw}, c.WithAlpha(0.25), c, 1.5 * u);
    const double s = 5.0 * u;
    canvas.Line({end.u - s, end.v - s}, {end.u + s, end.v + s}, c, 2.0 * u);
    canvas.Line({end.u - s, end.v + s}, {end.u + s, end.v - s}, c, 2.0 * u);
  } else if (r.success) {
    canvas.Dot(end, 5.0 * u, kPaperColour);
    canvas.Dot(end, 3.8 * u, c);
  } else {
    canvas.Ring(end, 5.0 * u, c, 2.0 * u);
  }
}

std::vector<LegendEntry> Legend(const std::vector<WorldMapRun>& runs) {
  int success = 0, collision = 0, timeout = 0;
  for (const WorldMapRun& run : runs) {
    if (run.result->success) {
      ++success;
    } else if (run.result->collision) {
      ++collision;
    } else {
      ++timeout;
    }
  }
  auto entry = [](LegendEntry::Swatch swatch, const Colour& colour, std::string label) {
    LegendEntry e;
    e.swatch = swatch;
    e.colour = colour;
    e.label = std::move(label);
    return e;
  };
  std::vector<LegendEntry> entries = {
      entry(LegendEntry::Swatch::kDot, kCylinderColour, "cylinder (r 0.075 m)"),
      entry(LegendEntry::Swatch::kArrow, kInkColour, "start (collision outline)"),
      entry(LegendEntry::Swatch::kDashedLine, kGoalColour, "goal tolerance"),
      entry(LegendEntry::Swatch::kLine, kSuccessColour, absl::StrCat("success (", success, ")")),
      entry(LegendEntry::Swatch::kLine, kCollisionColour,
            absl::StrCat("collision (", collision, ")")),
      entry(LegendEntry::Swatch::kLine, kTimeoutColour, absl::StrCat("timeout (", timeout, ")"))};
  return entries;
}

struct Layout {
  double width = 0.0, height = 0.0, f = 0.0;
  double title_top = 0.0;
  PixelRect legend;
  int legend_columns = 1;
  MapView view;
  double captions_top = 0.0;
  int caption_columns = 1;
  int caption_rows = 0;
  double caption_pitch = 0.0;
};

Layout Arrange(Canvas& canvas, const MetricBounds& b, const std::vector<LegendEntry>& legend,
               const std::vector<WorldMapRun>& runs, const WorldMapOptions& options) {
  Layout l;
  l.width = options.width_px;
  l.f = std::clamp(0.011 * l.width, 8.0, 60.0);
  const double f = l.f;
  double top = 0.6 * f;
  if (!options.title.empty()) {
    l.title_top = top;
    top += 2.0 * f;
  }
  const double legend_px = 0.9 * f;
  double column_w = 0.0;
  for (const LegendEntry& e : legend) {
    column_w = std::max(column_w, canvas.TextWidth(e.label, legend_px) + 3.9 * legend_px);
  }
  int columns = static_cast<int>(legend.size());
  while (columns > 1 && columns * column_w + 1.6 * legend_px > 0.96 * l.width) {
    columns = (columns + 1) / 2;
  }
  const double legend_w = std::min(columns * column_w + 1.6 * legend_px, 0.98 * l.width);
  l.legend_columns = columns;
  l.legend = {0.5 * (l.width - legend_w), top, legend_w,
              LegendHeight(LegendRows(static_cast<int>(legend.size()), columns), legend_px)};
  top += l.legend.height + 0.8 * f;

  const double left = 4.0 * f, right = 1.2 * f;
  l.view.rect.left = left;
  l.view.rect.top = top;
  l.view.rect.width = std::max(l.width - left - right, 10.0);
  l.view.scale = l.view.rect.width / (b.y_max - b.y_min);
  l.view.rect.height = l.view.scale * (b.x_max - b.x_min);
  l.view.x_min = b.x_min;
  l.view.y_min = b.y_min;
  top += l.view.rect.height + 3.2 * f;

  const int lines = std::min(static_cast<int>(runs.size()), kMaxCaptionLines) +
                    (static_cast<int>(runs.size()) > kMaxCaptionLines ? 1 : 0);
  l.caption_columns = lines > 6 ? 2 : 1;
  l.caption_rows = (lines + l.caption_columns - 1) / l.caption_columns;
  l.caption_pitch = 1.45 * f;
  l.captions_top = top;
  top += l.caption_rows * l.caption_pitch + 0.6 * f;
  l.height = std::ceil(top);
  return l;
}

void DrawPicture(cairo_t* cr, const Layout& l, const MetricBounds& b, const sim::BarnWorld& world,
                 const std::vector<WorldMapRun>& runs, const std::vector<LegendEntry>& legend,
                 const WorldMapOptions& options) {
  Canvas canvas(cr);
  const double f = l.f;
  canvas.set_unit(f / 15.5);
  const double u = canvas.unit();
  canvas.FillRect({0.0, 0.0, l.width, l.height}, kPaperColour);
  if (!options.title.empty()) {
    const double size = canvas.FitTextSize(options.title, 1.3 * f, 0.95 * l.width, true);
    canvas.Text(options.title, {0.5 * l.width, l.title_top + 0.7 * f}, size, kInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, true);
  }
  const MapView& view = l.view;
  DrawMapFrame(canvas, view, b, f);
  cairo_save(cr);
  cairo_rectangle(cr, view.rect.left, view.rect.top, view.rect.width, view.rect.height);
  cairo_clip(cr);
  for (const geometry::Circle& c : world.obstacles) {
    canvas.Dot(view(c.centre), std::max(c.radius * view.scale, 1.0), kCylinderColour);
  }
  const PixelPoint goal = view(world.goal);
  canvas.Dot(goal, world.goal_tolerance * view.scale, kGoalColour.WithAlpha(0.08));
  DashedRing(canvas, goal, world.goal_tolerance * view.scale, kGoalColour, 1.6 * u, 6.0 * u);
  canvas.Dot(goal, 4.0 * u, kGoalColour);
  canvas.Text("goal", {goal.u, goal.v - world.goal_tolerance * view.scale - 0.4 * f}, 0.85 * f,
              kGoalColour, Canvas::HAlign::kCentre, Canvas::VAlign::kBottom, true);
  for (const WorldMapRun& run : runs) DrawRun(canvas, view, run, options.collision_outline);
  DrawOutline(canvas, view, options.collision_outline, world.start, kPaperColour.WithAlpha(0.6),
              kInkColour, 1.5 * u);
  const PixelPoint start = view(world.start.Position());
  const PixelPoint ahead = view(world.start.Transform({0.5, 0.0}));
  canvas.Arrow(start, ahead, kInkColour, 1.8 * u, 9.0 * u);
  canvas.Text("start", {start.u, start.v + 0.3 * view.scale + 0.3 * f}, 0.85 * f, kInkColour,
              Canvas::HAlign::kCentre, Canvas::VAlign::kTop, true);
  cairo_restore(cr);
  DrawLegend(canvas, l.legend, legend, l.legend_columns, 0.9 * f);

  // Captions, column by column, each after a dot in its run's colour.
  const double column_w = (l.width - 2.0 * view.rect.left) / l.caption_columns;
  const int shown = std::min(static_cast<int>(runs.size()), kMaxCaptionLines);
  for (int k = 0; k < shown; ++k) {
    const int column = k / std::max(l.caption_rows, 1), row = k % std::max(l.caption_rows, 1);
    const double left = view.rect.left + column * column_w;
    const double v = l.captions_top + (row + 0.5) * l.caption_pitch;
    canvas.Dot({left + 0.4 * f, v}, 0.35 * f, OutcomeColour(*runs[k].result));
    const std::string text = Caption(runs[k]);
    canvas.Text(text, {left + 1.2 * f, v}, canvas.FitTextSize(text, 0.9 * f, column_w - 1.6 * f),
                kInkColour, Canvas::HAlign::kLeft, Canvas::VAlign::kMiddle);
  }
  if (static_cast<int>(runs.size()) > shown) {
    const int k = shown;
    const int column = k / std::max(l.caption_rows, 1), row = k % std::max(l.caption_rows, 1);
    canvas.Text(absl::StrCat("... and ", runs.size() - shown, " more runs"),
                {view.rect.left + column * column_w + 1.2 * f,
                 l.captions_top + (row + 0.5) * l.caption_pitch},
                0.9 * f, kMutedInkColour, Canvas::HAlign::kLeft, Canvas::VAlign::kMiddle);
  }
}

}  // namespace

absl::Status RenderWorldMap(const std::string& path, const sim::BarnWorld& world,
                            const std::vector<WorldMapRun>& runs, const WorldMapOptions& options) {
  if (absl::StatusOr<ImageFormat> format = ImageFormatForPath(path); !format.ok()) {
    return format.status();
  }
  if (options.width_px < 200 || options.width_px > kMaxImagePx) {
    return absl::InvalidArgumentError(absl::StrCat("world map width must be in [200, ", kMaxImagePx,
                                                   "] px, got ", options.width_px));
  }
  for (const WorldMapRun& run : runs) {
    if (run.result == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("world map run '", run.label, "' has no result"));
    }
  }
  const MetricBounds bounds = WorldBounds(world, runs, options.collision_outline.BoundingRadius());
  const std::vector<LegendEntry> legend = Legend(runs);
  // Text widths need a Cairo context: measure on a scratch surface.
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t* measure = cairo_create(scratch);
  Canvas canvas(measure);
  const Layout layout = Arrange(canvas, bounds, legend, runs, options);
  cairo_destroy(measure);
  cairo_surface_destroy(scratch);
  if (layout.height > kMaxImagePx) {
    return absl::InvalidArgumentError(absl::StrCat("world map would be ", layout.height,
                                                   " px tall (at most ", kMaxImagePx,
                                                   "): use a smaller width"));
  }
  return WriteCairoImage(path, options.width_px, static_cast<int>(layout.height), [&](cairo_t* cr) {
    DrawPicture(cr, layout, bounds, world, runs, legend, options);
  });
}

}  // namespace mirage::render
