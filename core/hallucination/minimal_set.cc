#include "core/hallucination/minimal_set.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/geometry/ray_cast.h"

namespace mirage::hallucination {
namespace {

using geometry::Circle;
using geometry::OrientedBox;
using geometry::Segment;
using geometry::Vec2;

constexpr double kMinPieceLength = 1e-4;  // metres; shorter wall pieces are dropped

// Appends the parts of 'wall' outside every box of the swept footprint. 'inside' is scratch.
void AppendOutside(const Segment& wall, const SweptFootprint& swept,
                   std::vector<std::pair<double, double>>& inside, std::vector<Segment>* out) {
  const Vec2 d = wall.b - wall.a;
  const double length = d.Norm();
  if (length < kMinPieceLength) return;
  const geometry::Ray line{wall.a, d * (1.0 / length)};
  const Vec2 middle = (wall.a + wall.b) * 0.5;
  inside.clear();
  for (const OrientedBox& box : swept.boxes()) {
    // Bounding circles first: most boxes are nowhere near the wall.
    const double reach = box.BoundingRadius() + 0.5 * length;
    if ((box.centre - middle).SquaredNorm() > reach * reach) continue;
    double t_in, t_out;
    if (!geometry::LineBoxInterval(line, box, &t_in, &t_out)) continue;
    t_in = std::max(t_in, 0.0);
    t_out = std::min(t_out, length);
    if (t_in < t_out) inside.emplace_back(t_in, t_out);
  }
  std::sort(inside.begin(), inside.end());
  double from = 0.0;
  auto emit = [&](double to) {
    if (to - from >= kMinPieceLength)
      out->push_back({line.origin + line.direction * from, line.origin + line.direction * to});
  };
  for (const auto& [t_in, t_out] : inside) {
    if (t_in > from) emit(t_in);
    from = std::max(from, t_out);
  }
  if (from < length) emit(length);
}

}  // namespace

absl::Status MinimalConfig::Validate() const {
  if (!(triple_half_span_m > 0.0 && triple_stride_m > 0.0 && straight_tolerance_m >= 0.0 &&
        point_radius_m > 0.0 && std::isfinite(triple_half_span_m) &&
        std::isfinite(triple_stride_m) && std::isfinite(straight_tolerance_m) &&
        std::isfinite(point_radius_m))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "minimal set needs positive triple_half_span_m, triple_stride_m, point_radius_m and "
        "straight_tolerance_m >= 0, got ",
        triple_half_span_m, ", ", triple_stride_m, ", ", point_radius_m, ", ",
        straight_tolerance_m));
  }
  return absl::OkStatus();
}

namespace {

// Adds the walls (and, when 'points', the degenerate points) for the chord from path length
// 'from' to 'to', with c_m every 'stride' strictly between them.
void AddChord(const Plan& plan, const SweptFootprint& swept, double half_width,
              const MinimalConfig& config, double from, double to, bool points,
              std::vector<std::pair<double, double>>& scratch, MinimalSet* set) {
  const Vec2 cc = plan.PositionAt(from);
  const Vec2 cg = plan.PositionAt(to);
  const Vec2 chord = cg - cc;
  const double chord_length = chord.Norm();
  if (chord_length < 1e-9) return;  // a closed loop has no chord to mirror across
  const Vec2 normal{-chord.y / chord_length, chord.x / chord_length};
  const int steps = static_cast<int>(std::floor((to - from) / config.triple_stride_m + 1e-9));
  for (int k = 1; k < steps; ++k) {
    const Vec2 cm = plan.PositionAt(from + k * config.triple_stride_m);
    const double offset = (cm - cc).Dot(normal);  // signed distance of c_m from the chord
    if (std::abs(offset) <= config.straight_tolerance_m) continue;
    const Vec2 cm_mirror = cm - normal * (2.0 * offset);
    const Vec2 inward = normal * (offset > 0.0 ? -1.0 : 1.0);  // from c_m towards c_m'
    if (2.0 * std::abs(offset) > 2.0 * half_width) {
      AppendOutside({cm + inward * half_width, cm_mirror - inward * half_width}, swept, scratch,
                    &set->walls);
    } else if (points) {
      const Circle point{cm + inward * (half_width + config.point_radius_m), config.point_radius_m};
      if (swept.IsClear(point.centre, point.radius - 1e-9)) set->points.push_back(point);
    }
  }
}

}  // namespace

MinimalSet BuildMinimalSet(const Plan& plan, const SweptFootprint& swept, double half_width,
                           const MinimalConfig& config) {
  MinimalSet set;
  std::vector<std::pair<double, double>> scratch;
  const double length = plan.Length();
  if (length < 2.0 * config.triple_stride_m) return set;
  for (double span = 2.0 * config.triple_half_span_m;; span *= 2.0) {
    const bool smallest = span == 2.0 * config.triple_half_span_m;
    const bool whole = span >= length;
    if (whole) span = length;
    // Windows overlap by half; the last one ends at the plan's end.
    const double step = 0.5 * span;
    for (double from = 0.0;; from += step) {
      const bool last = from + span >= length - 1e-9;
      if (last) from = length - span;
      AddChord(plan, swept, half_width, config, from, from + span, smallest, scratch, &set);
      if (last) break;
    }
    if (whole || !config.multiscale) break;
  }
  return set;
}

void CastMinimalSet(const geometry::BeamFan& fan, const MinimalSet& set, float* hits) {
  const Vec2 o = fan.origin();
  const double* cx = fan.cos();
  const double* sy = fan.sin();
  double lo, hi;
  for (const Segment& wall : set.walls) {
    // Ray o + t d meets a + u e where t = (w x e) / (d x e), u = (w x d) / (d x e), w = a - o.
    const Vec2 w = wall.a - o, e = wall.b - wall.a;
    auto visit = [&](int first, int last) {
      for (int i = first; i <= last; ++i) {
        const double denom = cx[i] * e.y - sy[i] * e.x;
        const double t_num = w.x * e.y - w.y * e.x;
        const double u_num = w.x * sy[i] - w.y * cx[i];
        // Hit when denom != 0, t >= 0 and 0 <= u <= 1 (signs compared without dividing).
        const bool hit = denom != 0.0 && t_num * denom >= 0.0 && u_num * denom >= 0.0 &&
                         std::abs(u_num) <= std::abs(denom);
        const double t = hit ? t_num / denom : static_cast<double>(hits[i]);
        hits[i] = std::min(hits[i], static_cast<float>(t));
      }
    };
    if (fan.SegmentSector(wall, &lo, &hi)) {
      fan.ForBeamsInSector(lo, hi, visit);
    } else {
      visit(0, fan.beams() - 1);
    }
  }
  for (const Circle& point : set.points) {
    auto visit = [&](int first, int last) {
      for (int i = first; i <= last; ++i) {
        const double t = geometry::RayCast(fan.BeamRay(i), point);
        if (t < hits[i]) hits[i] = static_cast<float>(t);
      }
    };
    if (fan.CircleSector(point, &lo, &hi)) {
      fan.ForBeamsInSector(lo, hi, visit);
    } else {
      visit(0, fan.beams() - 1);
    }
  }
}

}  // namespace mirage::hallucination
