// GridPlanner's path from the grid search's cells: shortened by straight segments that cost no
// more than the grid path they replace, then resampled every path_spacing.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/navigation/grid_planner.h"  // the class whose members these are

namespace mirage::navigation {
namespace {

// Longest straight segment the path shortening tries, in path cells.
constexpr int kMaxShortcutCells = 80;

}  // namespace

double GridPlanner::SegmentCost(double ax, double ay, double bx, double by,
                                const uint8_t* states) const {
  const int n = n_;
  const double dx = bx - ax, dy = by - ay;
  const double len = std::sqrt(dx * dx + dy * dy);
  int ix = static_cast<int>(std::floor(ax)), iy = static_cast<int>(std::floor(ay));
  const int ex = static_cast<int>(std::floor(bx)), ey = static_cast<int>(std::floor(by));
  const int sx = dx > 0.0 ? 1 : -1, sy = dy > 0.0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double t_dx = dx != 0.0 ? 1.0 / std::abs(dx) : kInf;
  const double t_dy = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
  double t_x = dx > 0.0 ? (ix + 1 - ax) * t_dx : dx < 0.0 ? (ax - ix) * t_dx : kInf;
  double t_y = dy > 0.0 ? (iy + 1 - ay) * t_dy : dy < 0.0 ? (ay - iy) * t_dy : kInf;
  auto factor = [&](int cx, int cy) -> double {
    if (cx < 0 || cy < 0 || cx >= n || cy >= n) return -1.0;
    return CellCost(cy * n + cx, states);
  };
  double t = 0.0, cost = 0.0;
  const int max_steps = std::abs(ex - ix) + std::abs(ey - iy) + 2;
  for (int step = 0; step <= max_steps; ++step) {
    const double f = factor(ix, iy);
    if (f < 0.0) return -1.0;
    const double t_next = std::min({t_x, t_y, 1.0});
    cost += (t_next - t) * len * f;
    if (t_next >= 1.0 || (ix == ex && iy == ey)) {
      if (t_next < 1.0) cost += (1.0 - t_next) * len * f;  // rounding at the last cell
      return cost;
    }
    t = t_next;
    constexpr double kTie = 1e-9;
    if (t_x < t_y - kTie) {
      ix += sx;
      t_x += t_dx;
    } else if (t_y < t_x - kTie) {
      iy += sy;
      t_y += t_dy;
    } else {  // through a corner: the two side cells must be clear too
      if (factor(ix + sx, iy) < 0.0 || factor(ix, iy + sy) < 0.0) return -1.0;
      ix += sx;
      iy += sy;
      t_x += t_dx;
      t_y += t_dy;
    }
  }
  return -1.0;  // lost the end cell (rounding): no shortcut
}

void GridPlanner::BuildPath(const OccupancyGrid& grid, geometry::Vec2 start, geometry::Vec2 goal,
                            bool goal_inside, std::vector<geometry::Vec2>* path) {
  const int n = n_;
  const double res = grid.resolution();
  const double ox = grid.origin_ix(), oy = grid.origin_iy();
  const uint8_t* states = grid.cells();
  // Vertices in window cell coordinates: the start, the path cell centres, the goal (inside),
  // with the cost so far of the grid path in the same measure as SegmentCost (each step's
  // length split evenly between the two cells it joins).
  vertices_.clear();
  cells_g_.clear();
  auto factor = [&](int cell) {
    const float c = CellCost(cell, states);
    return c >= 0.0f ? static_cast<double>(c) : static_cast<double>(cost_of_d2_[d2_[cell]]);
  };
  const geometry::Vec2 s{start.x / res - ox, start.y / res - oy};
  vertices_.push_back(s);
  cells_g_.push_back(0.0f);
  double cost = 0.0;
  geometry::Vec2 prev = s;
  double prev_factor = factor(cells_.front());
  for (size_t i = 0; i < cells_.size(); ++i) {
    const int c = cells_[i];
    const geometry::Vec2 v{c % n + 0.5, c / n + 0.5};
    const double f = factor(c);
    cost += (v - prev).Norm() * 0.5 * (prev_factor + f);
    vertices_.push_back(v);
    cells_g_.push_back(static_cast<float>(cost));
    prev = v;
    prev_factor = f;
  }
  if (goal_inside) {
    const geometry::Vec2 v{goal.x / res - ox, goal.y / res - oy};
    cost += (v - prev).Norm() * prev_factor;
    vertices_.push_back(v);
    cells_g_.push_back(static_cast<float>(cost));
  }

  // Shortening: from each anchor, the farthest vertex whose straight segment is clear of lethal
  // cells and costs no more than the grid path it replaces.
  const size_t count = vertices_.size();
  size_t write = 1, anchor = 0;
  while (anchor + 1 < count) {
    size_t best = anchor + 1;
    const size_t limit = std::min(count - 1, anchor + kMaxShortcutCells);
    for (size_t j = anchor + 2; j <= limit; ++j) {
      const double c = SegmentCost(vertices_[anchor].x, vertices_[anchor].y, vertices_[j].x,
                                   vertices_[j].y, states);
      const double budget = cells_g_[j] - cells_g_[anchor];
      if (c < 0.0 || c > budget * (1.0 + 1e-5) + 1e-6) break;
      best = j;
    }
    vertices_[write++] = vertices_[best];  // write <= best: in place
    anchor = best;
  }
  vertices_.resize(write);

  // Resampling: each segment in equal steps of at most path_spacing, every vertex kept.
  const double step = config_.path_spacing / res;  // cells
  auto to_world = [&](geometry::Vec2 v) {
    return geometry::Vec2{(v.x + ox) * res, (v.y + oy) * res};
  };
  path->clear();
  path->push_back(start);
  auto add_segment = [&](geometry::Vec2 a, geometry::Vec2 b) {
    const double len = (b - a).Norm();
    const int m = std::max(1, static_cast<int>(std::ceil(len / step - 1e-9)));
    for (int k = 1; k < m; ++k)
      path->push_back(to_world(a + (b - a) * (static_cast<double>(k) / m)));
  };
  for (size_t i = 1; i < vertices_.size(); ++i) {
    add_segment(vertices_[i - 1], vertices_[i]);
    path->push_back(to_world(vertices_[i]));
  }
  if (goal_inside) {
    path->back() = goal;  // exactly, not through the cell coordinates
  } else {                // the straight line from the exit cell on
    add_segment(vertices_.back(), {goal.x / res - ox, goal.y / res - oy});
    path->push_back(goal);
  }
}

}  // namespace mirage::navigation
