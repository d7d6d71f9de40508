#include "client/render/scene_layers.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "client/render/style.h"

namespace mirage::render {
namespace {

using geometry::OrientedBox;
using geometry::Pose2;
using geometry::Vec2;

// Where beam i ends at 'range' metres, robot frame.
Vec2 BeamEnd(const geometry::LidarSpec& lidar, int i, double range) {
  const double a = lidar.mount.yaw + lidar.BeamAngle(i);
  return lidar.mount.Position() + Vec2{std::cos(a), std::sin(a)} * range;
}

std::vector<PixelPoint> BoxCorners(const ViewTransform& view, const OrientedBox& box) {
  std::vector<PixelPoint> corners;
  for (int k = 0; k < 4; ++k) corners.push_back(view.ToPixel(box.Corner(k)));
  return corners;
}

// The boxes of the swept footprint; rebuilt from the plan when the scan holds none.
std::vector<OrientedBox> SweptBoxes(const HallucinationPanel& p) {
  if (!p.scan.swept.boxes().empty()) return p.scan.swept.boxes();
  std::vector<OrientedBox> boxes;
  for (const Pose2& pose : p.plan.poses) boxes.push_back(p.footprint.At(pose));
  return boxes;
}

// End points of one scan as dots; rings where there is no return, drawn 'no_return_out_m'
// beyond the range circle (so the free stretches of several scans do not cover each other).
void DrawEndPoints(Canvas& canvas, const ViewTransform& view, const geometry::LidarSpec& lidar,
                   const std::vector<float>& ranges, const Colour& colour, double radius,
                   double no_return_out_m = 0.0) {
  const int n = std::min(lidar.beams, static_cast<int>(ranges.size()));
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(ranges[i])) continue;
    if (IsNoReturn(ranges[i], lidar.range_max)) {
      const PixelPoint at = view.ToPixel(BeamEnd(lidar, i, ranges[i] + no_return_out_m));
      canvas.Ring(at, radius, colour.WithAlpha(0.5), 0.5 * radius);
    } else {
      canvas.Dot(view.ToPixel(BeamEnd(lidar, i, ranges[i])), radius, colour);
    }
  }
}

// A polyline through the end points of 'ranges', split into runs: broken where neighbouring
// beams jump by more than kEnvelopeJumpM (an edge, not a surface; a beam alone between two
// edges is a dot), and faint and dashed where both beams of a segment have no return.
void DrawEnvelope(Canvas& canvas, const ViewTransform& view, const geometry::LidarSpec& lidar,
                  const std::vector<float>& ranges, const Colour& colour, double width) {
  constexpr double kEnvelopeJumpM = 0.2;
  const int n = std::min(lidar.beams, static_cast<int>(ranges.size()));
  std::vector<PixelPoint> run;
  bool run_faint = false;  // the run's segments join beams without return (a lone point: it)
  bool last_no_return = false;
  auto flush = [&]() {
    if (run.size() == 1) {
      canvas.Dot(run[0], 0.9 * width, run_faint ? colour.WithAlpha(0.45) : colour);
    } else if (run_faint) {
      canvas.Polyline(run, colour.WithAlpha(0.45), 0.75 * width, {2.5 * width, 2.0 * width});
    } else {
      canvas.Polyline(run, colour, width);
    }
    run.clear();
  };
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(ranges[i])) {
      flush();
      continue;
    }
    const PixelPoint at = view.ToPixel(BeamEnd(lidar, i, ranges[i]));
    const bool no_return = IsNoReturn(ranges[i], lidar.range_max);
    if (!run.empty() && std::abs(ranges[i] - ranges[i - 1]) > kEnvelopeJumpM) flush();
    if (run.empty()) {
      run_faint = no_return;
    } else {
      const bool faint = last_no_return && no_return;
      if (run.size() >= 2 && faint != run_faint) {
        const PixelPoint joint = run.back();
        flush();
        run.push_back(joint);
      }
      run_faint = faint;
    }
    run.push_back(at);
    last_no_return = no_return;
  }
  flush();
}

}  // namespace

bool IsNoReturn(float range, double range_max) {
  return range >= range_max - 1e-4 * std::max(1.0, range_max);
}

void DrawObstacleDisc(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const PixelPoint c = view.ToPixel(p.lidar.mount.Position());
  canvas.Dot(c, p.lidar.range_max * view.scale(), kObstacleColour);
}

void DrawSweptFootprint(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const std::vector<OrientedBox> boxes = SweptBoxes(p);
  if (boxes.empty()) return;
  cairo_t* cr = canvas.cr();
  for (const OrientedBox& box : boxes) {
    const std::vector<PixelPoint> c = BoxCorners(view, box);
    cairo_move_to(cr, c[0].u, c[0].v);
    for (int k = 1; k < 4; ++k) cairo_line_to(cr, c[k].u, c[k].v);
    cairo_close_path(cr);
  }
  // Every box has the same orientation, so the non-zero rule fills their union. Stroking all
  // outlines at twice the edge width and then filling the union over them leaves only the
  // outer half of the strokes: an outline of the union's boundary alone.
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  canvas.SetColour(kSweptEdgeColour);
  canvas.SetLine(2.0 * 1.2 * canvas.unit());
  cairo_stroke_preserve(cr);
  canvas.SetColour(kSweptFillColour);
  cairo_fill(cr);
}

void DrawSensorRange(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const geometry::LidarSpec& lidar = p.lidar;
  const PixelPoint c = view.ToPixel(lidar.mount.Position());
  canvas.SetColour(kRangeColour);
  const double u = canvas.unit();
  canvas.SetLine(u, {6.0 * u, 4.0 * u});
  cairo_new_sub_path(canvas.cr());
  cairo_arc(canvas.cr(), c.u, c.v, lidar.range_max * view.scale(), 0.0, 2.0 * M_PI);
  cairo_stroke(canvas.cr());
  if (lidar.AngleMax() - lidar.angle_min < 2.0 * M_PI - 1e-3) {
    for (int i : {0, lidar.beams - 1}) {
      canvas.Line(c, view.ToPixel(BeamEnd(lidar, i, lidar.range_max)), kRangeColour, u,
                  {6.0 * u, 4.0 * u});
    }
  }
}

void DrawFootprintsAlongPlan(Canvas& canvas, const ViewTransform& view,
                             const HallucinationPanel& p) {
  const std::vector<OrientedBox> boxes = SweptBoxes(p);
  const int n = static_cast<int>(boxes.size());
  for (int k = kFootprintEvery; k < n + kFootprintEvery - 1; k += kFootprintEvery) {
    const int index = std::min(k, n - 1);  // always end with the last box
    canvas.Polygon(BoxCorners(view, boxes[index]), Colour{}.WithAlpha(0.0), kFootprintColour,
                   canvas.unit());
  }
}

void DrawScan(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const std::vector<float>& exit = p.scan.exits.exit;
  const int n = std::min(p.lidar.beams, static_cast<int>(exit.size()));
  const PixelPoint sensor = view.ToPixel(p.lidar.mount.Position());
  for (int i = 0; i < n; i += kRayEvery) {
    if (!std::isfinite(exit[i])) continue;
    canvas.Line(sensor, view.ToPixel(BeamEnd(p.lidar, i, exit[i])), kScanColour.WithAlpha(0.3),
                0.8 * canvas.unit());
  }
  DrawEndPoints(canvas, view, p.lidar, exit, kScanColour, 1.8 * canvas.unit());
}

void DrawEnvelopes(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  DrawEnvelope(canvas, view, p.lidar, p.scan.max_range, kMaxRangeColour, 2.0 * canvas.unit());
  DrawEnvelope(canvas, view, p.lidar, p.scan.exits.exit, kScanColour, 2.0 * canvas.unit());
}

void DrawSampledScans(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const double lane_m = kNoReturnLanePx * canvas.unit() / view.scale();
  for (size_t k = 0; k < p.sampled_scans.size(); ++k) {
    const int lane = static_cast<int>(k % kSampleColourCount);
    DrawEndPoints(canvas, view, p.lidar, p.sampled_scans[k], kSampleColours[lane],
                  1.6 * canvas.unit(), (lane + 1) * lane_m);
  }
}

void DrawMinimalSet(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  for (const geometry::Segment& wall : p.scan.minimal.walls) {
    canvas.Line(view.ToPixel(wall.a), view.ToPixel(wall.b), kInkColour, 3.5 * canvas.unit());
  }
  for (const geometry::Circle& point : p.scan.minimal.points) {
    canvas.Dot(view.ToPixel(point.centre),
               std::max(point.radius * view.scale(), 3.0 * canvas.unit()), kInkColour);
  }
}

void DrawLocalGoal(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const double n = p.local_goal.Norm();
  if (!(n > 1e-9) || !std::isfinite(n)) return;
  const Vec2 tip = p.local_goal * (kLocalGoalArrowM / n);
  canvas.Arrow(view.ToPixel({0.0, 0.0}), view.ToPixel(tip), kGoalColour, 2.5 * canvas.unit(),
               14.0 * canvas.unit());
}

void DrawPlan(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const hallucination::Plan& plan = p.plan;
  if (plan.poses.empty()) return;
  std::vector<PixelPoint> line;
  for (const Pose2& pose : plan.poses) line.push_back(view.ToPixel(pose.Position()));
  const double u = canvas.unit();
  canvas.Polyline(line, kPlanColour, 3.0 * u);
  canvas.Dot(line.back(), 4.5 * u, kPlanColour);
  // Arrowhead a little way along the path, pointing the way it is travelled; the heading at
  // c_t when the plan does not move (or has no arc lengths).
  const double length = plan.arc_length.size() == plan.poses.size() ? plan.Length() : 0.0;
  PixelPoint tip;
  double du = 0.0, dv = 0.0;
  if (length > 0.05) {
    // Just ahead of the footprint at c_t, so the robot's outline does not cover it.
    const double s =
        std::min(p.footprint.HalfLength() + p.footprint.centre_offset_x + 0.2, 0.5 * length);
    tip = view.ToPixel(plan.PositionAt(s));
    const PixelPoint back = view.ToPixel(plan.PositionAt(s - 0.02));
    du = tip.u - back.u;
    dv = tip.v - back.v;
  } else {
    const Pose2& c = plan.poses.front();
    const Vec2 ahead = c.Position() + Vec2{std::cos(c.yaw), std::sin(c.yaw)} * 0.35;
    const PixelPoint from = view.ToPixel(c.Position());
    tip = view.ToPixel(ahead);
    canvas.Line(from, tip, kPlanColour, 3.0 * u);
    du = tip.u - from.u;
    dv = tip.v - from.v;
  }
  canvas.ArrowHead(tip, du, dv, 16.0 * u, kPlanColour);
}

void DrawRobotAndSensor(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p) {
  const Pose2 c_t = p.plan.poses.empty() ? Pose2{} : p.plan.poses.front();
  canvas.Polygon(BoxCorners(view, p.footprint.At(c_t)), kInkColour.WithAlpha(0.06), kInkColour,
                 2.5 * canvas.unit());
  const PixelPoint sensor = view.ToPixel(p.lidar.mount.Position());
  canvas.Dot(sensor, 5.0 * canvas.unit(), kPaperColour);
  canvas.Dot(sensor, 3.5 * canvas.unit(), kInkColour);
}

}  // namespace mirage::render
