#ifndef MIRAGE_CORE_PLANNING_DWA_GEOMETRY_H_
#define MIRAGE_CORE_PLANNING_DWA_GEOMETRY_H_

// The DWA planner's internals (dwa_planner.cc only): rollout poses and the footprint box, the
// per-cycle obstacle lookup built from the scan, the footprint and field-of-view tests against
// it, and the scoring helpers.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/geometry/pose.h"
#include "core/planning/dwa_planner.h"

namespace mirage::planning::dwa_internal {

using geometry::Vec2;

inline constexpr int kMaxSamplesPerAxis = 1000;
inline constexpr int kMaxSteps = 1000;
inline constexpr int kMaxCells = 1 << 20;  // the lookup grid coarsens beyond this many cells
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline bool FinitePositive(double x) { return std::isfinite(x) && x > 0.0; }
inline bool FiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// A rollout pose: the footprint centre (robot frame at the scan, metres) and heading cos/sin.
struct BoxPose {
  double x, y, c, s;
};

// The footprint rectangle and the row of circles that covers it (the quick test: when every
// circle is clear of returns, so is the rectangle).
struct Box {
  double half_length = 0.0;  // along the robot's x
  double half_width = 0.0;
  double offset = 0.0;  // rectangle centre ahead of the base origin
  int circles = 1;
  double circle_radius = 0.0;
  double first_circle = 0.0;  // offset of circle 0 from the centre along the major axis
  double circle_spacing = 0.0;
  bool along_x = true;  // circles along the robot's x (else its y)
  double bounding_radius = 0.0;
};

inline Box MakeBox(double half_length, double half_width, double offset) {
  Box b;
  b.half_length = half_length;
  b.half_width = half_width;
  b.offset = offset;
  b.along_x = half_length >= half_width;
  const double major = b.along_x ? half_length : half_width;
  const double minor = b.along_x ? half_width : half_length;
  // Circle k covers a slice 2 * major / n long of the rectangle: radius sqrt(slice^2/4 + minor^2),
  // within 12% of 'minor' for n = ceil(2 major / minor) (3 for a Jackal).
  b.circles = std::clamp(static_cast<int>(std::ceil(2.0 * major / minor)), 1, 8);
  b.circle_spacing = 2.0 * major / b.circles;
  b.first_circle = -major + 0.5 * b.circle_spacing;
  b.circle_radius = std::sqrt(0.25 * b.circle_spacing * b.circle_spacing + minor * minor);
  b.bounding_radius = std::sqrt(half_length * half_length + half_width * half_width);
  return b;
}

inline BoxPose CentreAt(const Box& box, double x, double y, double c, double s) {
  return {x + c * box.offset, y + s * box.offset, c, s};
}

// A run of returns (consecutive in the scan) within kClusterRadius of its first one: a near
// cylinder gives dozens of returns millimetres apart, and testing the first decides for all of
// them unless the footprint passes within the run's radius of it.
struct Cluster {
  Vec2 rep;          // the run's first return
  double radius;     // distance from 'rep' to the farthest member
  int first, count;  // members: Scratch::points[first, first + count)
};
inline constexpr double kClusterRadius = 0.015;  // m

// An admissible sample and what its score needs.
struct Candidate {
  int id;  // sample index: its poses are Scratch::poses[offset[id], offset[id + 1])
  robot::Twist twist;
  geometry::Pose2 end;   // at sim_time
  double clearance;      // metres, capped
  double goal_distance;  // forward point to the local goal (0 when reaching the goal)
  bool reaches_goal;     // passes within goal_tolerance of the goal
};

// Per-call working memory, reused by each thread's calls (the planner itself stays immutable).
struct Scratch {
  std::vector<Vec2> beam_dir;  // sensor-frame beam directions for layouts other than info_'s
  std::vector<Vec2> points;    // returns in the robot frame, scan order
  std::vector<Cluster> clusters, sorted;
  std::vector<int> cluster_cell;
  std::vector<int> cell_start;    // clusters of cell i: sorted[cell_start[i], cell_start[i + 1])
  std::vector<uint8_t> occupied;  // cells holding a return
  std::vector<float> column;      // distance transform, first pass (cells)
  std::vector<float> dist;        // distance field: metres from the cell centre to the nearest
                                  // occupied cell centre, capped
  std::vector<int> env_site;
  std::vector<float> env_value, env_bound;
  std::vector<BoxPose> poses;  // rollout poses, sample i's from offset[i] to offset[i + 1]
  std::vector<int> offset;
  std::vector<double> inflate;  // sample i's footprint growth (metres): the sweep between poses
  std::vector<Candidate> admissible;
  std::vector<double> goal_term, path_term, clearance_term, velocity_term, score;
  std::vector<int> order;
};

// The scan's returns bucketed on a robot-frame grid, with a distance field on the same cells.
class ObstacleIndex {
 public:
  ObstacleIndex(Scratch& scratch, double x_min, double y_min, double x_max, double y_max,
                double resolution, double field_range)
      : s_(scratch) {
    h_ = resolution;
    const double w = std::max(x_max - x_min, resolution), hgt = std::max(y_max - y_min, resolution);
    const double cells = (w / h_) * (hgt / h_);
    if (cells > kMaxCells) h_ *= std::sqrt(cells / kMaxCells) * 1.01;
    inv_h_ = 1.0 / h_;
    nx_ = static_cast<int>(std::ceil(w * inv_h_));
    ny_ = static_cast<int>(std::ceil(hgt * inv_h_));
    x0_ = x_min;
    y0_ = y_min;
    field_cells_ = static_cast<int>(std::ceil(field_range * inv_h_)) + 1;
  }

  double resolution() const { return h_; }
  // Largest error of Field() as a lower bound on the distance to the nearest return (both the
  // query and the return snap to cell centres).
  double FieldError() const { return h_ * M_SQRT2; }

  bool Inside(Vec2 p) const {
    return p.x >= x0_ && p.y >= y0_ && p.x < x0_ + nx_ * h_ && p.y < y0_ + ny_ * h_;
  }

  // Groups Scratch::points (all inside the grid) into clusters, buckets them by cell and
  // computes the distance field.
  void Build() {
    const int n_cells = nx_ * ny_;
    s_.occupied.assign(n_cells, 0);
    s_.clusters.clear();
    const std::vector<Vec2>& pts = s_.points;
    for (size_t i = 0; i < pts.size(); ++i) {
      s_.occupied[CellIndex(pts[i])] = 1;
      if (!s_.clusters.empty()) {
        Cluster& c = s_.clusters.back();
        const double d = (pts[i] - c.rep).Norm();
        if (d <= kClusterRadius) {
          c.radius = std::max(c.radius, d);
          ++c.count;
          continue;
        }
      }
      s_.clusters.push_back({pts[i], 0.0, static_cast<int>(i), 1});
    }
    std::vector<int>& start = s_.cell_start;
    start.assign(n_cells + 1, 0);
    const size_t n = s_.clusters.size();
    s_.cluster_cell.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const int c = CellIndex(s_.clusters[i].rep);
      s_.cluster_cell[i] = c;
      ++start[c];
    }
    for (int c = 1; c <= n_cells; ++c) start[c] += start[c - 1];  // exclusive ends
    s_.sorted.resize(n);
    for (size_t i = n; i-- > 0;) s_.sorted[--start[s_.cluster_cell[i]]] = s_.clusters[i];
    BuildField();
  }

  // Distance (metres, capped) from the cell containing (x, y) to the nearest occupied cell.
  double Field(double x, double y) const {
    return s_.dist[static_cast<size_t>(Row(y)) * nx_ + Col(x)];
  }

  // Calls f(cluster) for every cluster whose first return lies in a cell overlapping
  // [xa, xb] x [ya, yb], until f returns false; false when f stopped it.
  template <typename F>
  bool ForClustersIn(double xa, double ya, double xb, double yb, F&& f) const {
    const int c0 = Col(xa), c1 = Col(xb), r0 = Row(ya), r1 = Row(yb);
    const int* start = s_.cell_start.data();
    const Cluster* cl = s_.sorted.data();
    for (int r = r0; r <= r1; ++r) {
      const int base = r * nx_;
      for (int k = start[base + c0], e = start[base + c1 + 1]; k < e; ++k) {
        if (!f(cl[k])) return false;
      }
    }
    return true;
  }

  const Vec2* points() const { return s_.points.data(); }

 private:
  int Col(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - x0_) * inv_h_)), 0, nx_ - 1);
  }
  int Row(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - y0_) * inv_h_)), 0, ny_ - 1);
  }
  int CellIndex(Vec2 p) const { return Row(p.y) * nx_ + Col(p.x); }

  // Exact Euclidean distance transform of the occupied cells (Felzenszwalb and Huttenlocher):
  // columns by two sweeps, then rows by the lower envelope of parabolas. Distances beyond
  // field_cells_ are not needed and are capped there, which also keeps far cells out of the
  // envelope.
  void BuildField() {
    const int nx = nx_, ny = ny_;
    const float cap = static_cast<float>(field_cells_);
    const uint8_t* occ = s_.occupied.data();
    s_.column.resize(static_cast<size_t>(nx) * ny);
    s_.dist.resize(static_cast<size_t>(nx) * ny);
    float* g = s_.column.data();
    for (int r = 0; r < ny; ++r) {
      float* row = g + static_cast<size_t>(r) * nx;
      const uint8_t* o = occ + static_cast<size_t>(r) * nx;
      if (r == 0) {
        for (int c = 0; c < nx; ++c) row[c] = o[c] ? 0.0f : cap;
      } else {
        const float* prev = row - nx;
        for (int c = 0; c < nx; ++c) row[c] = o[c] ? 0.0f : std::min(prev[c] + 1.0f, cap);
      }
    }
    for (int r = ny - 2; r >= 0; --r) {
      float* row = g + static_cast<size_t>(r) * nx;
      const float* next = row + nx;
      for (int c = 0; c < nx; ++c) row[c] = std::min(row[c], next[c] + 1.0f);
    }
    s_.env_site.resize(nx);
    s_.env_value.resize(nx);
    s_.env_bound.resize(nx + 1);
    int* v = s_.env_site.data();
    float* fv = s_.env_value.data();
    float* z = s_.env_bound.data();
    const float h = static_cast<float>(h_);
    for (int r = 0; r < ny; ++r) {
      const float* row = g + static_cast<size_t>(r) * nx;
      float* out = s_.dist.data() + static_cast<size_t>(r) * nx;
      int k = -1;
      for (int q = 0; q < nx; ++q) {
        if (row[q] >= cap) continue;
        const float fq = row[q] * row[q];
        const float qf = static_cast<float>(q);
        if (k < 0) {
          k = 0;
          v[0] = q;
          fv[0] = fq;
          z[0] = -std::numeric_limits<float>::infinity();
          continue;
        }
        float s;
        while (true) {  // z[0] is -inf, so this stops at k = 0 at the latest
          const float vk = static_cast<float>(v[k]);
          s = ((fq + qf * qf) - (fv[k] + vk * vk)) / (2.0f * (qf - vk));
          if (s > z[k]) break;
          --k;
        }
        ++k;
        v[k] = q;
        fv[k] = fq;
        z[k] = s;
      }
      if (k < 0) {
        std::fill(out, out + nx, cap * h);
        continue;
      }
      z[k + 1] = std::numeric_limits<float>::infinity();
      int j = 0;
      for (int q = 0; q < nx; ++q) {
        const float qf = static_cast<float>(q);
        while (z[j + 1] < qf) ++j;
        const float d = qf - static_cast<float>(v[j]);
        out[q] = std::min(std::sqrt(d * d + fv[j]), cap) * h;
      }
    }
  }

  Scratch& s_;
  double x0_ = 0.0, y0_ = 0.0, h_ = 0.05, inv_h_ = 20.0;
  int nx_ = 1, ny_ = 1;
  int field_cells_ = 1;
};

// Tests the footprint at one pose against the returns.
class FootprintTest {
 public:
  FootprintTest(const Box& box, const ObstacleIndex& index)
      : box_(box),
        index_(index),
        margin_(index.resolution()),
        accept_(box.circle_radius + index.FieldError()) {}

  // False when the rectangle at 'p' (a centre pose), grown by 'inflate' metres on every side,
  // touches a return (contact counts). Else 'clearance' receives the distance from the
  // rectangle (not grown) to the nearest return: within kClusterRadius when it is below one
  // cell, else the covering circles' estimate (never below one cell).
  bool Free(const BoxPose& p, double inflate, double* clearance) const {
    const double ux = box_.along_x ? p.c : -p.s, uy = box_.along_x ? p.s : p.c;
    double d_min = kInf;
    for (int k = 0; k < box_.circles; ++k) {
      const double o = box_.first_circle + k * box_.circle_spacing;
      d_min = std::min(d_min, index_.Field(p.x + ux * o, p.y + uy * o));
    }
    const double estimate = d_min - box_.circle_radius;
    if (d_min > accept_ + inflate) {
      *clearance = estimate;
      return true;
    }
    const double hl = box_.half_length + inflate, hw = box_.half_width + inflate;
    const double ac = std::abs(p.c), as = std::abs(p.s);
    const double grow = margin_ + kClusterRadius;
    const double ex = ac * (hl + grow) + as * (hw + grow);
    const double ey = as * (hl + grow) + ac * (hw + grow);
    const Vec2* pts = index_.points();
    double best = kInf;
    // Outside distance components of 'q' from the rectangle (negative: inside that slab).
    auto excess = [&](const Vec2& q, double* ax, double* ay) {
      const double dx = q.x - p.x, dy = q.y - p.y;
      *ax = std::abs(p.c * dx + p.s * dy) - hl;
      *ay = std::abs(-p.s * dx + p.c * dy) - hw;
    };
    const bool free =
        index_.ForClustersIn(p.x - ex, p.y - ey, p.x + ex, p.y + ey, [&](const Cluster& cl) {
          double ax, ay;
          excess(cl.rep, &ax, &ay);
          if (ax <= 0.0 && ay <= 0.0) return false;
          const double reach = margin_ + cl.radius;
          if (ax > reach || ay > reach) return true;  // every member is beyond the margin
          const double mx = std::max(ax, 0.0), my = std::max(ay, 0.0);
          const double d = std::sqrt(mx * mx + my * my);
          if (d > cl.radius) {
            best = std::min(best, d - cl.radius);
            return true;
          }
          for (int m = cl.first; m < cl.first + cl.count; ++m) {
            excess(pts[m], &ax, &ay);
            if (ax <= 0.0 && ay <= 0.0) return false;
            const double mxm = std::max(ax, 0.0), mym = std::max(ay, 0.0);
            best = std::min(best, std::sqrt(mxm * mxm + mym * mym));
          }
          return true;
        });
    if (!free) return false;
    best += inflate;
    *clearance = best <= margin_ ? best : std::max(margin_, std::min(best, estimate));
    return true;
  }

  // How deep the deepest return inside the rectangle at 'p' lies (metres from the nearest
  // side; 0 on the boundary); negative when none touches it.
  double Penetration(const BoxPose& p) const {
    const double hl = box_.half_length, hw = box_.half_width;
    const double ex = std::abs(p.c) * hl + std::abs(p.s) * hw + kClusterRadius;
    const double ey = std::abs(p.s) * hl + std::abs(p.c) * hw + kClusterRadius;
    const Vec2* pts = index_.points();
    double depth = -1.0;
    index_.ForClustersIn(p.x - ex, p.y - ey, p.x + ex, p.y + ey, [&](const Cluster& cl) {
      for (int m = cl.first; m < cl.first + cl.count; ++m) {
        const double dx = pts[m].x - p.x, dy = pts[m].y - p.y;
        const double ax = hl - std::abs(p.c * dx + p.s * dy);
        const double ay = hw - std::abs(-p.s * dx + p.c * dy);
        if (ax >= 0.0 && ay >= 0.0) depth = std::max(depth, std::min(ax, ay));
      }
      return true;
    });
    return depth;
  }

 private:
  const Box& box_;
  const ObstacleIndex& index_;
  double margin_;  // exact distances are computed for returns this close to the rectangle
  double accept_;  // circles whose field value exceeds this are clear of every return
};

// Whether a footprint lies in space the scan has seen: no point of its outline (sampled every
// kOutlineStep) lies behind a return, i.e. farther from the sensor than the range its beam or
// either neighbour returned (less kViewTolerance). Points outside the field of view pass (the
// scan says nothing there). Used on the part of a rollout the robot needs to stop: a command is
// admissible only if it could stop in known free space.
class ViewTest {
 public:
  ViewTest(const Scan& scan, const Box& box) : scan_(scan) {
    const geometry::LidarSpec& l = scan.layout;
    inverse_mount_ = l.mount.Inverse();
    const double hl = box.half_length, hw = box.half_width;
    const Vec2 corners[4] = {{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}};
    for (int k = 0; k < 4; ++k) {
      const Vec2 a = corners[k], b = corners[(k + 1) % 4];
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).Norm() / kOutlineStep)));
      for (int i = 0; i < n; ++i) outline_.push_back(a + (b - a) * (static_cast<double>(i) / n));
    }
  }

  bool InView(const BoxPose& p) const {
    const geometry::LidarSpec& l = scan_.layout;
    for (const Vec2& o : outline_) {
      const Vec2 q =
          inverse_mount_.Transform({p.x + p.c * o.x - p.s * o.y, p.y + p.s * o.x + p.c * o.y});
      const double r = q.Norm() - kViewTolerance;
      if (r <= 0.0) continue;
      double a = std::atan2(q.y, q.x) - l.angle_min;
      a -= 2.0 * M_PI * std::floor(a / (2.0 * M_PI));  // [0, 2 pi) from beam 0
      const int i = static_cast<int>(std::lround(a / l.angle_increment));
      if (i < 0 || i >= l.beams) continue;
      for (int j = std::max(0, i - 1); j <= std::min(l.beams - 1, i + 1); ++j) {
        const double range = scan_.ranges[j];
        if (range >= l.range_min && range <= l.range_max && range < r) return false;
      }
    }
    return true;
  }

 private:
  static constexpr double kOutlineStep = 0.1;     // m
  static constexpr double kViewTolerance = 0.02;  // m
  const Scan& scan_;
  geometry::Pose2 inverse_mount_;
  std::vector<Vec2> outline_;
};

// Distance from 'p' to the polyline path[first..last]; with 'open_end' its last segment runs
// on past path[last] (the goal: driving on through it is not leaving the path).
inline double PathDistance(const std::vector<Vec2>& path, size_t first, size_t last, bool open_end,
                           Vec2 p) {
  if (first == last) return (p - path[first]).Norm();
  double best = kInf;
  for (size_t i = first; i < last; ++i) {
    const Vec2 a = path[i], d = path[i + 1] - a;
    const double len2 = d.SquaredNorm();
    double u = len2 > 0.0 ? (p - a).Dot(d) / len2 : 0.0;
    u = std::max(u, 0.0);
    if (!(open_end && i + 1 == last)) u = std::min(u, 1.0);
    best = std::min(best, (p - (a + d * u)).Norm());
  }
  return best;
}

// Brings one score term to a common scale over the admissible samples (the DWA paper
// normalises each term before weighting). 'benefit' false: smaller is better.
inline void Normalize(DwaNormalization mode, bool benefit, std::vector<double>* values) {
  std::vector<double>& x = *values;
  if (x.empty()) return;
  if (mode == DwaNormalization::kMinMax) {
    const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
    const double lo = *lo_it, hi = *hi_it, range = hi - lo;
    for (double& e : x) {
      e = range > 1e-12 ? (benefit ? (e - lo) : (hi - e)) / range : 0.0;
    }
    return;
  }
  double sum = 0.0;
  for (double e : x) sum += e;
  for (double& e : x) e = sum > 1e-12 ? (benefit ? e : -e) / sum : 0.0;
}

}  // namespace mirage::planning::dwa_internal

#endif  // MIRAGE_CORE_PLANNING_DWA_GEOMETRY_H_
