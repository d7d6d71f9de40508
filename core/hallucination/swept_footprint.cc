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

// Keeps a direction component away from zero so the slab arithmetic below stays finite (the
// sign does not matter: the slab's two distances are sorted afterwards).
inline float NonZero(float d) { return std::fabs(d) < 1e-12f ? 1e-12f : d; }

inline float Min(float a, float b) { return b < a ? b : a; }
inline float Max(float a, float b) { return a < b ? b : a; }

}  // namespace

bool SweptFootprint::IsClear(Vec2 p, double clearance) const {
  for (const OrientedBox& b : boxes_) {
    const double reach = b.BoundingRadius() + clearance;
    if ((p - b.centre).SquaredNorm() > reach * reach) continue;
    if (b.Distance(p) < clearance) return false;
  }
  return true;
}

SweptFootprintCaster::SweptFootprintCaster(const geometry::LidarSpec& lidar) : fan_(lidar) {
  for (int i = 0; i < lidar.beams; ++i) {
    beam_x_.push_back(static_cast<float>(fan_.cos()[i]));
    beam_y_.push_back(static_cast<float>(fan_.sin()[i]));
  }
}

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

// Every beam's reach 0, nothing pending, no box seen yet; the slab scratch sized to n beams.
void SweptFootprintCaster::ResetScratch(int n) {
  reach_.assign(n, 0.0f);
  pending_.clear();
  last_box_.assign(n, -2);
  last_pending_.assign(n, -1);
  last_in_.resize(n);
  last_out_.resize(n);
  t_in_.resize(n);
  t_out_.resize(n);
}

// Each box's slab intervals along the beams it can cross, merged per beam into the reach from
// the sensor or set aside as pending; then ResolvePending. The box loop, with its vectorised
// slab pass, is the hot path and stays whole here.
void SweptFootprintCaster::Cast(const SweptFootprint& swept, BeamExits* out) {
  const int n = fan_.beams();
  const auto range_max = static_cast<float>(fan_.spec().range_max);
  ResetScratch(n);
  const Vec2 origin = fan_.origin();

  // Adds an interval to beam i: extends its reach, or waits as pending (returns its index).
  auto add = [&](int i, float fin, float fout) -> int {
    if (fin <= reach_[i] + kTouch) {
      reach_[i] = std::max(reach_[i], fout);
      return -1;
    }
    if (fin >= range_max) return -1;
    pending_.push_back({i, fin, fout});
    return static_cast<int>(pending_.size()) - 1;
  };
  const std::vector<OrientedBox>& boxes = swept.boxes();
  for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
    const OrientedBox& box = boxes[k];
    const Vec2 lo = box.ToLocal(origin);
    // Beyond range_max a box cannot change any result.
    if (lo.Norm() - box.BoundingRadius() > range_max) continue;
    const auto c = static_cast<float>(box.cos_yaw), s = static_cast<float>(box.sin_yaw);
    const auto ox = static_cast<float>(lo.x), oy = static_cast<float>(lo.y);
    const auto hl = static_cast<float>(box.half_length), hw = static_cast<float>(box.half_width);
    auto visit = [&](int first, int last) {
      // Slab intervals for the whole run of beams, branch-free so that it vectorises.
      const float* __restrict bx = beam_x_.data();
      const float* __restrict by = beam_y_.data();
      float* __restrict tin = t_in_.data();
      float* __restrict tout = t_out_.data();
      for (int i = first; i <= last; ++i) {
        const float dx = NonZero(c * bx[i] + s * by[i]);
        const float dy = NonZero(-s * bx[i] + c * by[i]);
        const float ix = 1.0f / dx, iy = 1.0f / dy;
        const float x1 = (-hl - ox) * ix, x2 = (hl - ox) * ix;
        const float y1 = (-hw - oy) * iy, y2 = (hw - oy) * iy;
        tin[i] = Max(Min(x1, x2), Min(y1, y2));
        tout[i] = Min(Max(x1, x2), Max(y1, y2));
      }
      for (int i = first; i <= last; ++i) {
        float fin = tin[i], fout = tout[i];
        if (fin > fout || fout < 0.0f) continue;  // misses, or lies behind the sensor
        if (last_box_[i] == k - 1) {
          // The gap to the previous placement is inside their hull: one bridged interval.
          const float prev_in = last_in_[i], prev_out = last_out_[i];
          last_in_[i] = fin;
          last_out_[i] = fout;
          last_box_[i] = k;
          fin = std::min(fin, prev_in);
          fout = std::max(fout, prev_out);
          if (last_pending_[i] >= 0) {  // Grow the previous placement's pending interval.
            Pending& p = pending_[last_pending_[i]];
            p.t_in = std::min(p.t_in, fin);
            p.t_out = std::max(p.t_out, fout);
            continue;
          }
        } else {
          last_in_[i] = fin;
          last_out_[i] = fout;
          last_box_[i] = k;
        }
        last_pending_[i] = add(i, fin, fout);
      }
    };
    double a, b;
    if (fan_.BoxSector(box, &a, &b)) {
      fan_.ForBeamsInSector(a, b, visit);
    } else {
      visit(0, n - 1);
    }
  }

  ResolvePending(range_max, out);
}

// Intervals that started beyond the reach when they were seen: bucket them by beam, sort each
// beam's few by entry, and sweep once - extend the reach while they touch it, and the first one
// that does not is the re-entry.
void SweptFootprintCaster::ResolvePending(float range_max, BeamExits* out) {
  const int n = fan_.beams();
  out->exit.resize(n);
  out->reentry.assign(n, range_max);
  bucket_start_.assign(n + 1, 0);
  for (const Pending& p : pending_) ++bucket_start_[p.beam + 1];
  for (int i = 0; i < n; ++i) bucket_start_[i + 1] += bucket_start_[i];
  sorted_.resize(pending_.size());
  fill_ = bucket_start_;
  for (const Pending& p : pending_) sorted_[fill_[p.beam]++] = p;
  for (int i = 0; i < n; ++i) {
    Pending* first = sorted_.data() + bucket_start_[i];
    Pending* last = sorted_.data() + bucket_start_[i + 1];
    if (first != last) {
      std::sort(first, last, [](const Pending& a, const Pending& b) { return a.t_in < b.t_in; });
      for (const Pending* p = first; p != last; ++p) {
        if (p->t_in > reach_[i] + kTouch) {
          out->reentry[i] = std::min(p->t_in, range_max);
          break;
        }
        reach_[i] = std::max(reach_[i], p->t_out);
      }
    }
    out->exit[i] = std::min(reach_[i], range_max);
  }
}

}  // namespace mirage::hallucination
