#include "core/hallucination/swept_footprint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mirage::hallucination {
namespace {

using geometry::OrientedBox;
using geometry::Vec2;

// Two intervals closer than this (metres) along a beam count as touching.
constexpr float kTouch = 1e-6f;

// The interval of the line o + t (cx, sy) inside the box, in the box frame: 'lo' is the
// ray origin already in box coordinates. Returns false when the line misses.
inline bool SlabInterval(Vec2 lo, double dx, double dy, double hl, double hw, double* t_in,
                         double* t_out) {
  double a = -std::numeric_limits<double>::infinity();
  double b = std::numeric_limits<double>::infinity();
  if (std::abs(dx) > 1e-15) {
    const double inv = 1.0 / dx;
    double t1 = (-hl - lo.x) * inv, t2 = (hl - lo.x) * inv;
    if (t1 > t2) std::swap(t1, t2);
    a = t1;
    b = t2;
  } else if (std::abs(lo.x) > hl) {
    return false;
  }
  if (std::abs(dy) > 1e-15) {
    const double inv = 1.0 / dy;
    double t1 = (-hw - lo.y) * inv, t2 = (hw - lo.y) * inv;
    if (t1 > t2) std::swap(t1, t2);
    a = std::max(a, t1);
    b = std::min(b, t2);
  } else if (std::abs(lo.y) > hw) {
    return false;
  }
  *t_in = a;
  *t_out = b;
  return a <= b;
}

}  // namespace

void SweptFootprint::Reset(const geometry::Footprint& footprint, const Plan& plan) {
  boxes_.clear();
  boxes_.reserve(plan.poses.size());
  for (const geometry::Pose2& p : plan.poses) boxes_.push_back(footprint.At(p));
}

bool SweptFootprint::Contains(Vec2 p, double tolerance) const {
  for (const OrientedBox& b : boxes_) {
    if ((p - b.centre).Norm() > b.BoundingRadius() + tolerance) continue;
    if (b.Contains(p, tolerance)) return true;
  }
  return false;
}

double SweptFootprint::Distance(Vec2 p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const OrientedBox& b : boxes_) {
    if ((p - b.centre).Norm() - b.BoundingRadius() >= best) continue;
    best = std::min(best, b.Distance(p));
    if (best == 0.0) break;
  }
  return best;
}

void SweptFootprintCaster::Cast(const SweptFootprint& swept, BeamExits* out) {
  const int n = fan_.beams();
  const auto range_max = static_cast<float>(fan_.spec().range_max);
  reach_.assign(n, 0.0f);
  pending_.clear();
  last_box_.assign(n, -2);
  last_in_.resize(n);
  last_out_.resize(n);
  const double* cx = fan_.cos();
  const double* sy = fan_.sin();
  const Vec2 origin = fan_.origin();

  auto add = [&](int i, float fin, float fout) {
    if (fin <= reach_[i] + kTouch) {
      reach_[i] = std::max(reach_[i], fout);
    } else if (fin < range_max) {
      pending_.push_back({i, fin, fout});
    }
  };
  const std::vector<OrientedBox>& boxes = swept.boxes();
  for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
    const OrientedBox& box = boxes[k];
    const Vec2 lo = box.ToLocal(origin);
    // Beyond range_max a box cannot change any result.
    if (lo.Norm() - box.BoundingRadius() > range_max) continue;
    const double c = box.cos_yaw, s = box.sin_yaw;
    auto visit = [&](int first, int last) {
      for (int i = first; i <= last; ++i) {
        const double dx = c * cx[i] + s * sy[i];
        const double dy = -s * cx[i] + c * sy[i];
        double t_in, t_out;
        if (!SlabInterval(lo, dx, dy, box.half_length, box.half_width, &t_in, &t_out)) continue;
        if (t_out < 0.0) continue;
        const auto fin = static_cast<float>(t_in), fout = static_cast<float>(t_out);
        add(i, fin, fout);
        if (last_box_[i] == k - 1) {  // Bridge the gap to the previous placement.
          add(i, std::min(fin, last_in_[i]), std::max(fout, last_out_[i]));
        }
        last_box_[i] = k;
        last_in_[i] = fin;
        last_out_[i] = fout;
      }
    };
    double a, b;
    if (fan_.BoxSector(box, &a, &b)) {
      fan_.ForBeamsInSector(a, b, visit);
    } else {
      visit(0, n - 1);
    }
  }

  // Intervals seen before the run that reaches them: relax until nothing extends.
  for (bool changed = !pending_.empty(); changed;) {
    changed = false;
    for (const Pending& p : pending_) {
      if (p.t_in <= reach_[p.beam] + kTouch && p.t_out > reach_[p.beam]) {
        reach_[p.beam] = p.t_out;
        changed = true;
      }
    }
  }

  out->exit.resize(n);
  out->reentry.assign(n, range_max);
  for (int i = 0; i < n; ++i) out->exit[i] = std::min(reach_[i], range_max);
  for (const Pending& p : pending_) {
    if (p.t_in > reach_[p.beam] + kTouch && p.t_in < out->reentry[p.beam]) {
      out->reentry[p.beam] = p.t_in;
    }
  }
}

}  // namespace mirage::hallucination
