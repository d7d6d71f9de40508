#include "core/navigation/grid_planner.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "absl/strings/str_cat.h"

namespace mirage::navigation {
namespace {

constexpr int kMaxRadiusCells = 150;  // keeps squared distances within uint16
constexpr double kSqrt2 = 1.41421356237309515;
// Traversal factor of a lethal cell (start region only): this plus kLethalDepthCost times the
// depth into lethal space (0 at the lethal edge, 1 on an occupied cell).
constexpr double kLethalCost = 100.0;
constexpr double kLethalDepthCost = 100.0;
// Heuristic scale: breaks ties between equal-cost nodes towards the deeper one (at most 0.1%
// above the optimal cost).
constexpr float kTieBreak = 1.001f;
// Node tags: generation << 4 | closed bit | direction of the move from the parent (0..7).
constexpr uint32_t kClosedBit = 8;
constexpr uint32_t kParentMask = 7;
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
// How far from the start, in window sides, a goal is planned for as a point (GridPlanner::Plan).
constexpr double kGoalReachSides = 4.0;

absl::Status Bad(const char* field, const char* rule, double value) {
  return absl::InvalidArgumentError(
      absl::StrCat("GridPlannerConfig.", field, " must be ", rule, ", got ", value));
}

}  // namespace

absl::Status GridPlannerConfig::Validate() const {
  if (!(std::isfinite(robot_radius) && robot_radius > 0.0)) {
    return Bad("robot_radius", "positive and finite", robot_radius);
  }
  if (!(std::isfinite(inflation_radius) && inflation_radius >= robot_radius)) {
    return Bad("inflation_radius", "finite and >= robot_radius", inflation_radius);
  }
  if (!(std::isfinite(inflation_weight) && inflation_weight >= 0.0)) {
    return Bad("inflation_weight", "finite and >= 0", inflation_weight);
  }
  if (!(std::isfinite(unknown_cost) && unknown_cost >= 0.0)) {
    return Bad("unknown_cost", "finite and >= 0", unknown_cost);
  }
  if (!(std::isfinite(path_spacing) && path_spacing > 0.0)) {
    return Bad("path_spacing", "positive and finite", path_spacing);
  }
  return absl::OkStatus();
}

GridPlanner::GridPlanner(const GridPlannerConfig& config) : config_(config) {
  assert(config_.Validate().ok());
  heap_.reserve(1 << 14);
}

void GridPlanner::Prepare(double resolution) {
  if (resolution == prepared_resolution_) return;
  prepared_resolution_ = resolution;
  radius_cells_ = static_cast<int>(std::ceil(config_.inflation_radius / resolution - 1e-9));
  radius_cells_ = std::clamp(radius_cells_, 1, kMaxRadiusCells);
  far_d2_ = (radius_cells_ + 1) * (radius_cells_ + 1);
  const double lethal_m = config_.robot_radius - 0.5 * resolution;  // see the header
  const double q = std::max(lethal_m, 0.0) / resolution;
  lethal_d2_ = std::max(1, static_cast<int>(std::ceil(q * q - 1e-9)));
  cost_of_d2_.assign(far_d2_ + 1, 1.0f);
  for (int d2 = 0; d2 <= far_d2_; ++d2) {
    const double d = std::sqrt(static_cast<double>(d2)) * resolution;
    double factor = 1.0;
    if (d2 < lethal_d2_) {
      const double depth = lethal_m > 0.0 ? std::clamp(1.0 - d / lethal_m, 0.0, 1.0) : 1.0;
      factor = 1.0 + config_.inflation_weight + kLethalCost + kLethalDepthCost * depth;
    } else if (d < config_.inflation_radius && config_.inflation_radius > lethal_m) {
      factor += config_.inflation_weight *
                std::clamp((config_.inflation_radius - d) / (config_.inflation_radius - lethal_m),
                           0.0, 1.0);
    }
    cost_of_d2_[d2] = static_cast<float>(factor);
  }
  lethal_offsets_dx_.clear();
  lethal_offsets_dy_.clear();
  const int reach = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(lethal_d2_))));
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      if (dx * dx + dy * dy < lethal_d2_) {
        lethal_offsets_dx_.push_back(dx);
        lethal_offsets_dy_.push_back(dy);
      }
    }
  }
}

void GridPlanner::DistanceTransform(const OccupancyGrid& grid) {
  const int n = n_;
  const uint8_t* states = grid.cells();
  const int r = radius_cells_;
  const uint16_t cap = static_cast<uint16_t>(r + 1);
  const uint16_t far = static_cast<uint16_t>(far_d2_);
  uint16_t* d = d2_.data();
  // Pass 1: distance along the column (iy) to the nearest occupied cell, capped.
  for (int x = 0; x < n; ++x) d[x] = states[x] == OccupancyGrid::kOccupied ? 0 : cap;
  for (int y = 1; y < n; ++y) {
    const uint8_t* s = states + static_cast<size_t>(y) * n;
    uint16_t* row = d + static_cast<size_t>(y) * n;
    const uint16_t* prev = row - n;
    for (int x = 0; x < n; ++x) {
      const uint16_t up = static_cast<uint16_t>(std::min<int>(prev[x] + 1, cap));
      row[x] = s[x] == OccupancyGrid::kOccupied ? uint16_t{0} : up;
    }
  }
  for (int y = n - 2; y >= 0; --y) {
    uint16_t* row = d + static_cast<size_t>(y) * n;
    const uint16_t* next = row + n;
    for (int x = 0; x < n; ++x) {
      row[x] = static_cast<uint16_t>(std::min<int>(row[x], next[x] + 1));
    }
  }
  // Pass 2: along each row, d2(x) = min over |k| <= r of col(x + k)^2 + k^2 (exact up to r^2,
  // since a nearer obstacle is within r columns and then its column distance is exact).
  uint16_t* padded = row_.data();
  for (int y = 0; y < n; ++y) {
    uint16_t* row = d + static_cast<size_t>(y) * n;
    uint16_t row_min = cap;
    for (int x = 0; x < n; ++x) row_min = std::min(row_min, row[x]);
    if (row_min >= cap) {  // no obstacle within r rows: all far
      std::fill(row, row + n, far);
      continue;
    }
    int first = 0;
    while (row[first] >= cap) ++first;
    int last = n - 1;
    while (row[last] >= cap) --last;
    std::fill(padded, padded + r, far);
    std::fill(padded + r + n, padded + 2 * r + n, far);
    for (int x = 0; x < n; ++x) padded[r + x] = static_cast<uint16_t>(row[x] * row[x]);
    const int lo = std::max(0, first - r), hi = std::min(n, last + r + 1);
    std::fill(row, row + lo, far);
    std::fill(row + hi, row + n, far);
    for (int x = lo; x < hi; ++x) row[x] = padded[r + x];
    for (int k = 1; k <= r; ++k) {
      const int kk = k * k;
      const uint16_t* left = padded + r - k;
      const uint16_t* right = padded + r + k;
      for (int x = lo; x < hi; ++x) {
        const int m = std::min(left[x], right[x]) + kk;
        row[x] = static_cast<uint16_t>(std::min<int>(row[x], m));
      }
    }
    for (int x = lo; x < hi; ++x) row[x] = std::min(row[x], far);
  }
}

float GridPlanner::CellCost(int cell, const uint8_t* states) const {
  const int d2 = d2_[cell];
  if (d2 < lethal_d2_) return -1.0f;
  return cost_of_d2_[d2] + (states[cell] == OccupancyGrid::kUnknown
                                ? static_cast<float>(config_.unknown_cost)
                                : 0.0f);
}

bool GridPlanner::Lethal(const OccupancyGrid& grid, int ix, int iy) {
  Prepare(grid.resolution());
  const int n = grid.size();
  const uint8_t* states = grid.cells();
  for (size_t k = 0; k < lethal_offsets_dx_.size(); ++k) {
    const int x = ix + lethal_offsets_dx_[k], y = iy + lethal_offsets_dy_[k];
    if (x < 0 || y < 0 || x >= n || y >= n) continue;
    if (states[y * n + x] == OccupancyGrid::kOccupied) return true;
  }
  return false;
}

bool GridPlanner::Blocked(const OccupancyGrid& grid, const std::vector<geometry::Vec2>& path,
                          double lookahead) {
  bool leading = true;
  double arc = 0.0;
  int last_x = -1, last_y = -1;
  bool last_lethal = false;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i > 0) arc += (path[i] - path[i - 1]).Norm();
    if (arc > lookahead) break;
    int ix, iy;
    if (!grid.CellOf(path[i], &ix, &iy)) continue;
    if (ix != last_x || iy != last_y) {
      last_lethal = Lethal(grid, ix, iy);
      last_x = ix;
      last_y = iy;
    }
    if (!last_lethal) {
      leading = false;
    } else if (!leading) {
      return true;
    }
  }
  return false;
}

void GridPlanner::HeapPush(HeapEntry e) {
  heap_.push_back(e);
  HeapEntry* h = heap_.data();
  size_t i = heap_.size() - 1;
  while (i > 0) {
    const size_t parent = (i - 1) / 2;
    if (h[parent].f <= e.f) break;
    h[i] = h[parent];
    i = parent;
  }
  h[i] = e;
}

GridPlanner::HeapEntry GridPlanner::HeapPop() {
  HeapEntry* h = heap_.data();
  const HeapEntry top = h[0];
  const HeapEntry last = heap_.back();
  heap_.pop_back();
  const size_t size = heap_.size();
  if (size == 0) return top;
  size_t i = 0;
  for (;;) {
    size_t child = 2 * i + 1;
    if (child >= size) break;
    if (child + 1 < size) child += h[child + 1].f < h[child].f ? 1 : 0;
    if (!(h[child].f < last.f)) break;
    h[i] = h[child];
    i = child;
  }
  h[i] = last;
  return top;
}

absl::StatusOr<std::vector<geometry::Vec2>> GridPlanner::Plan(const OccupancyGrid& grid,
                                                              geometry::Vec2 start,
                                                              geometry::Vec2 goal) {
  std::vector<geometry::Vec2> path;
  absl::Status status = Plan(grid, start, goal, &path);
  if (!status.ok()) return status;
  return path;
}

// Where the search ends: the goal's cell when it is inside the window, else any cell on the
// sides of the window that face it; with the A* heuristic towards it.
struct GridPlanner::SearchGoal {
  int n = 0;                 // window side, cells
  double gx = 0, gy = 0;     // the goal in window cell coordinates
  int t_ix = -1, t_iy = -1;  // its cell, when inside
  bool inside = false;
  int target = -1;  // its cell index, when inside
  bool exit_left = false, exit_right = false, exit_down = false, exit_up = false;

  float Heuristic(int x, int y) const {
    if (inside) {
      const int ax = std::abs(x - t_ix), ay = std::abs(y - t_iy);
      return static_cast<float>(std::max(ax, ay) + (kSqrt2 - 1.0) * std::min(ax, ay));
    }
    const double ddx = x + 0.5 - gx, ddy = y + 0.5 - gy;
    return static_cast<float>(std::sqrt(ddx * ddx + ddy * ddy));
  }
  bool IsExit(int x, int y) const {
    return (exit_left && x == 0) || (exit_right && x == n - 1) || (exit_down && y == 0) ||
           (exit_up && y == n - 1);
  }
};

// Sizes the scratch to an n x n grid and starts a new node generation; returns its 'seen' tag.
uint32_t GridPlanner::BeginSearch(int n) {
  if (n != n_) {
    n_ = n;
    const size_t cells = static_cast<size_t>(n) * n;
    d2_.assign(cells, 0);
    nodes_.assign(cells, Node{0.0f, 0u});
    generation_ = 0;
    cells_.reserve(4 * static_cast<size_t>(n));
    cells_g_.reserve(4 * static_cast<size_t>(n) + 2);
    vertices_.reserve(4 * static_cast<size_t>(n) + 2);
  }
  if (row_.size() < static_cast<size_t>(n + 2 * radius_cells_)) {
    row_.resize(n + 2 * radius_cells_);
  }
  if (++generation_ >= (1u << 27)) {  // the tags' generation field wrapped: forget them all
    std::fill(nodes_.begin(), nodes_.end(), Node{0.0f, 0u});
    generation_ = 1;
  }
  return generation_ << 4;
}

// A* over the window's 8-connected cells (the hot loop, kept whole): lethal cells are entered
// only from lethal space, and no diagonal cuts a lethal corner. Returns the end cell, or -1.
int GridPlanner::Search(const OccupancyGrid& grid, const SearchGoal& target, int start_cell,
                        uint32_t seen) {
  const SearchGoal goal = target;  // a local copy: the node stores below cannot alias it
  const int n = grid.size();
  const uint32_t closed = seen | kClosedBit;
  const uint8_t* states = grid.cells();
  const float unknown_cost = static_cast<float>(config_.unknown_cost);
  Node* nodes = nodes_.data();
  const uint16_t* d2 = d2_.data();
  const int lethal_d2 = lethal_d2_;
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDy[k] * n + kDx[k];
  heap_.clear();
  nodes[start_cell] = {0.0f, seen};
  HeapPush({kTieBreak * goal.Heuristic(start_cell % n, start_cell / n), start_cell});
  while (!heap_.empty()) {
    const int cell = HeapPop().cell;
    Node& node = nodes[cell];
    if ((node.tag & ~kParentMask) == closed) continue;  // a stale entry
    node.tag |= kClosedBit;
    const int x = cell % n, y = cell / n;
    if (goal.inside ? cell == goal.target : goal.IsExit(x, y)) return cell;
    const float g = node.g;
    const bool from_lethal = d2[cell] < lethal_d2;
    const bool interior = x > 0 && y > 0 && x < n - 1 && y < n - 1;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!interior && (nx < 0 || ny < 0 || nx >= n || ny >= n)) continue;
      const int next = cell + offset[k];
      Node& nb = nodes[next];
      const bool nb_seen = (nb.tag & ~(kParentMask | kClosedBit)) == seen;
      if (nb_seen && (nb.tag & kClosedBit)) continue;
      const int nd2 = d2[next];
      if (!from_lethal) {
        if (nd2 < lethal_d2) continue;
        // No cutting past a lethal corner.
        if (k >= 4 && (d2[cell + kDx[k]] < lethal_d2 || d2[cell + kDy[k] * n] < lethal_d2)) {
          continue;
        }
      }
      float factor = cost_of_d2_[nd2];
      if (states[next] == OccupancyGrid::kUnknown) factor += unknown_cost;
      const float ng = g + (k >= 4 ? static_cast<float>(kSqrt2) : 1.0f) * factor;
      if (nb_seen && ng >= nb.g) continue;
      nb.g = ng;
      nb.tag = seen | static_cast<uint32_t>(k);
      HeapPush({ng + kTieBreak * goal.Heuristic(nx, ny), next});
    }
  }
  return -1;
}

// The grid path from start_cell to end_cell into cells_, following each cell's parent move.
void GridPlanner::TraceCells(int n, int start_cell, int end_cell) {
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDy[k] * n + kDx[k];
  const Node* nodes = nodes_.data();
  cells_.clear();
  for (int c = end_cell;; c -= offset[nodes[c].tag & kParentMask]) {
    cells_.push_back(c);
    if (c == start_cell) break;
  }
  std::reverse(cells_.begin(), cells_.end());
}

absl::Status GridPlanner::Plan(const OccupancyGrid& grid, geometry::Vec2 start, geometry::Vec2 goal,
                               std::vector<geometry::Vec2>* path) {
  path->clear();
  if (!(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(goal.x) &&
        std::isfinite(goal.y))) {
    return absl::InvalidArgumentError("GridPlanner::Plan: start and goal must be finite");
  }
  const double res = grid.resolution();
  if (config_.inflation_radius / res > kMaxRadiusCells) {
    return absl::InvalidArgumentError(absl::StrCat("GridPlannerConfig.inflation_radius is over ",
                                                   kMaxRadiusCells, " cells of ", res, " m"));
  }
  int s_ix, s_iy;
  if (!grid.CellOf(start, &s_ix, &s_iy)) {
    return absl::InvalidArgumentError(absl::StrCat("GridPlanner::Plan: start (", start.x, ", ",
                                                   start.y, ") is outside the grid window"));
  }
  Prepare(res);
  const int n = grid.size();
  // The work is bounded by the window, not by the goal's distance: a goal farther than
  // kGoalReachSides window sides from the start is taken as the point at that distance in its
  // direction (the exit cell towards it is the same in all but a rounding), so the straight
  // line beyond the window is never longer than that and no coordinate below overflows.
  goal = start + geometry::ClampNorm(goal - start, kGoalReachSides * n * res);
  const uint32_t seen = BeginSearch(n);
  DistanceTransform(grid);

  // The goal in window cell coordinates; inside or which sides of the window face it.
  SearchGoal target;
  target.n = n;
  target.gx = goal.x / res - grid.origin_ix();
  target.gy = goal.y / res - grid.origin_iy();
  target.inside = grid.CellOf(goal, &target.t_ix, &target.t_iy);
  target.target = target.inside ? target.t_iy * n + target.t_ix : -1;
  if (target.inside && CellCost(target.target, grid.cells()) < 0.0f) {
    return absl::NotFoundError("GridPlanner::Plan: the goal is in lethal space");
  }
  target.exit_left = target.gx < 0.0;
  target.exit_right = target.gx >= n;
  target.exit_down = target.gy < 0.0;
  target.exit_up = target.gy >= n;

  const int start_cell = s_iy * n + s_ix;
  const int end_cell = Search(grid, target, start_cell, seen);
  if (end_cell < 0) {
    return absl::NotFoundError(absl::StrCat("GridPlanner::Plan: no path from (", start.x, ", ",
                                            start.y, ") to (", goal.x, ", ", goal.y, ")"));
  }
  TraceCells(n, start_cell, end_cell);
  BuildPath(grid, start, goal, target.inside, path);
  return absl::OkStatus();
}

}  // namespace mirage::navigation
