#include "tests/support/cspace_search.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace mirage::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Stands for "no obstacle in this line yet" in the distance transform (finite, so the
// parabola arithmetic below stays exact for real distances).
constexpr double kFar = 1e20;

// 1-D squared Euclidean distance transform (Felzenszwalb & Huttenlocher) of f, in place.
void DistanceTransform1D(std::vector<double>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<double> d(n), z(n + 1);
  std::vector<int> v(n);
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  auto intersect = [&](int q, int p) {
    return ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * q - 2.0 * p);
  };
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
  f = d;
}

}  // namespace

CSpaceGrid::CSpaceGrid(geometry::Vec2 min, geometry::Vec2 max, double resolution)
    : min_(min),
      resolution_(resolution),
      nx_(static_cast<int>(std::ceil((max.x - min.x) / resolution))),
      ny_(static_cast<int>(std::ceil((max.y - min.y) / resolution))),
      obstacle_(static_cast<size_t>(nx_) * ny_, 0),
      free_(static_cast<size_t>(nx_) * ny_, 0) {}

geometry::Vec2 CSpaceGrid::Centre(int ix, int iy) const {
  return {min_.x + (ix + 0.5) * resolution_, min_.y + (iy + 0.5) * resolution_};
}

bool CSpaceGrid::Cell(geometry::Vec2 p, int* ix, int* iy) const {
  *ix = static_cast<int>(std::floor((p.x - min_.x) / resolution_));
  *iy = static_cast<int>(std::floor((p.y - min_.y) / resolution_));
  return *ix >= 0 && *iy >= 0 && *ix < nx_ && *iy < ny_;
}

void CSpaceGrid::Mark(geometry::Vec2 p) {
  int ix, iy;
  if (Cell(p, &ix, &iy)) obstacle_[Index(ix, iy)] = 1;
}

void CSpaceGrid::AddPoint(geometry::Vec2 p) { Mark(p); }

void CSpaceGrid::AddSegment(const geometry::Segment& s) {
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * s.Length() / resolution_)));
  for (int k = 0; k <= steps; ++k) Mark(s.a + (s.b - s.a) * (static_cast<double>(k) / steps));
}

void CSpaceGrid::AddCircle(const geometry::Circle& c) {
  Mark(c.centre);
  const int reach = static_cast<int>(std::ceil(c.radius / resolution_)) + 1;
  int cx, cy;
  Cell(c.centre, &cx, &cy);
  for (int iy = std::max(0, cy - reach); iy <= std::min(ny_ - 1, cy + reach); ++iy) {
    for (int ix = std::max(0, cx - reach); ix <= std::min(nx_ - 1, cx + reach); ++ix) {
      if ((Centre(ix, iy) - c.centre).Norm() <= c.radius) obstacle_[Index(ix, iy)] = 1;
    }
  }
}

void CSpaceGrid::AddOutside(const hallucination::SweptFootprint& swept) {
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      if (!swept.Contains(Centre(ix, iy))) obstacle_[Index(ix, iy)] = 1;
    }
  }
}

void CSpaceGrid::Inflate(double radius) {
  // Squared distance (in cells) to the nearest obstacle cell; the border is an obstacle.
  std::vector<double> dist(static_cast<size_t>(nx_) * ny_);
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const bool border = ix == 0 || iy == 0 || ix == nx_ - 1 || iy == ny_ - 1;
      dist[Index(ix, iy)] = (obstacle_[Index(ix, iy)] || border) ? 0.0 : kFar;
    }
  }
  std::vector<double> line;
  for (int iy = 0; iy < ny_; ++iy) {
    line.assign(dist.begin() + Index(0, iy), dist.begin() + Index(0, iy) + nx_);
    DistanceTransform1D(line);
    std::copy(line.begin(), line.end(), dist.begin() + Index(0, iy));
  }
  line.resize(ny_);
  for (int ix = 0; ix < nx_; ++ix) {
    for (int iy = 0; iy < ny_; ++iy) line[iy] = dist[Index(ix, iy)];
    DistanceTransform1D(line);
    for (int iy = 0; iy < ny_; ++iy) dist[Index(ix, iy)] = line[iy];
  }
  const double r_cells = radius / resolution_;
  for (size_t i = 0; i < dist.size(); ++i) free_[i] = dist[i] >= r_cells * r_cells ? 1 : 0;
}

bool CSpaceGrid::FreeAt(geometry::Vec2 p) const {
  int ix, iy;
  return Cell(p, &ix, &iy) && free_[Index(ix, iy)];
}

double CSpaceGrid::ShortestPath(geometry::Vec2 from, geometry::Vec2 to) const {
  int sx, sy, gx, gy;
  if (!Cell(from, &sx, &sy) || !Cell(to, &gx, &gy)) return kInf;
  if (!free_[Index(sx, sy)] || !free_[Index(gx, gy)]) return kInf;
  // 32 directions: (1,0), (1,1), (2,1), (3,1), (3,2) under all sign changes and swaps.
  std::vector<std::pair<int, int>> moves;
  for (auto [a, b] : std::vector<std::pair<int, int>>{{1, 0}, {1, 1}, {2, 1}, {3, 1}, {3, 2}}) {
    for (int sa : {-1, 1}) {
      for (int sb : {-1, 1}) {
        for (bool swap : {false, true}) {
          std::pair<int, int> m =
              swap ? std::make_pair(sb * b, sa * a) : std::make_pair(sa * a, sb * b);
          if (std::find(moves.begin(), moves.end(), m) == moves.end()) moves.push_back(m);
        }
      }
    }
  }
  auto line_free = [&](int x0, int y0, int dx, int dy) {
    const int steps = 4 * std::max(std::abs(dx), std::abs(dy));
    for (int k = 1; k <= steps; ++k) {
      const double u = static_cast<double>(k) / steps;
      const int x = static_cast<int>(std::lround(x0 + u * dx));
      const int y = static_cast<int>(std::lround(y0 + u * dy));
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_ || !free_[Index(x, y)]) return false;
    }
    return true;
  };
  std::vector<double> cost(free_.size(), kInf);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[Index(sx, sy)] = 0.0;
  open.push({0.0, Index(sx, sy)});
  const int goal = Index(gx, gy);
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost[i]) continue;
    if (i == goal) break;
    const int x = i % nx_, y = i / nx_;
    for (const auto& [dx, dy] : moves) {
      const int x2 = x + dx, y2 = y + dy;
      if (x2 < 0 || y2 < 0 || x2 >= nx_ || y2 >= ny_) continue;
      const int j = Index(x2, y2);
      const double nc = c + resolution_ * std::hypot(dx, dy);
      if (nc >= cost[j] || !line_free(x, y, dx, dy)) continue;
      cost[j] = nc;
      open.push({nc, j});
    }
  }
  // From the exact start point to the exact goal point, not cell centre to cell centre.
  const double end_correction = (from - Centre(sx, sy)).Norm() + (to - Centre(gx, gy)).Norm();
  return cost[goal] + end_correction;
}

}  // namespace mirage::testing
