#include "core/navigation/occupancy_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace mirage::navigation {
namespace {

absl::Status Bad(const char* field, const char* rule, double value) {
  return absl::InvalidArgumentError(
      absl::StrCat("GridConfig.", field, " must be ", rule, ", got ", value));
}

// Clips the segment (x0, y0) -> (x1, y1) to the box [0, hi] x [0, hi] (Liang-Barsky). Returns
// false when nothing is left; sets *end_clipped when the far end was moved.
bool ClipSegment(double hi, double* x0, double* y0, double* x1, double* y1, bool* end_clipped) {
  const double dx = *x1 - *x0, dy = *y1 - *y0;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {*x0, hi - *x0, *y0, hi - *y0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  *end_clipped = t1 < 1.0;
  const double ox = *x0, oy = *y0;
  *x0 = ox + t0 * dx;
  *y0 = oy + t0 * dy;
  *x1 = ox + t1 * dx;
  *y1 = oy + t1 * dy;
  return true;
}

}  // namespace

absl::Status GridConfig::Validate() const {
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    return Bad("resolution", "positive and finite", resolution);
  }
  if (size_cells < 8 || size_cells > 8192) return Bad("size_cells", "in [8, 8192]", size_cells);
  if (!(std::isfinite(hit_log_odds) && hit_log_odds > 0.0)) {
    return Bad("hit_log_odds", "positive and finite", hit_log_odds);
  }
  if (!(std::isfinite(miss_log_odds) && miss_log_odds < 0.0)) {
    return Bad("miss_log_odds", "negative and finite", miss_log_odds);
  }
  if (!(std::isfinite(min_log_odds) && min_log_odds < 0.0)) {
    return Bad("min_log_odds", "negative and finite", min_log_odds);
  }
  if (!(std::isfinite(max_log_odds) && max_log_odds > 0.0)) {
    return Bad("max_log_odds", "positive and finite", max_log_odds);
  }
  if (!(std::isfinite(occupied_log_odds) && occupied_log_odds > min_log_odds &&
        occupied_log_odds < max_log_odds)) {
    return Bad("occupied_log_odds", "between min_log_odds and max_log_odds", occupied_log_odds);
  }
  if (!(std::isfinite(max_trace_range) && max_trace_range > 0.0)) {
    return Bad("max_trace_range", "positive and finite", max_trace_range);
  }
  return absl::OkStatus();
}

OccupancyGrid::OccupancyGrid(const GridConfig& config) : config_(config) {
  assert(config_.Validate().ok());
  const size_t cells = static_cast<size_t>(config_.size_cells) * config_.size_cells;
  log_odds_.assign(cells, 0.0f);
  state_.assign(cells, kUnknown);
  stamp_.assign(cells, 0);
  origin_ix_ = origin_iy_ = -config_.size_cells / 2;
}

geometry::Vec2 OccupancyGrid::origin() const {
  return {origin_ix_ * config_.resolution, origin_iy_ * config_.resolution};
}

bool OccupancyGrid::CellOf(geometry::Vec2 p, int* ix, int* iy) const {
  const double fx = std::floor(p.x / config_.resolution);
  const double fy = std::floor(p.y / config_.resolution);
  if (!(std::abs(fx) < 1e9 && std::abs(fy) < 1e9)) return false;  // also NaN
  const int x = static_cast<int>(fx) - origin_ix_;
  const int y = static_cast<int>(fy) - origin_iy_;
  if (x < 0 || y < 0 || x >= config_.size_cells || y >= config_.size_cells) return false;
  *ix = x;
  *iy = y;
  return true;
}

geometry::Vec2 OccupancyGrid::CellCentre(int ix, int iy) const {
  return {(origin_ix_ + ix + 0.5) * config_.resolution,
          (origin_iy_ + iy + 0.5) * config_.resolution};
}

bool OccupancyGrid::OccupiedAt(geometry::Vec2 p) const {
  int ix, iy;
  return CellOf(p, &ix, &iy) && Occupied(ix, iy);
}

void OccupancyGrid::Clear() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
  std::fill(state_.begin(), state_.end(), kUnknown);
}

void OccupancyGrid::Update(int i, float delta) {
  const float v = std::clamp(log_odds_[i] + delta, static_cast<float>(config_.min_log_odds),
                             static_cast<float>(config_.max_log_odds));
  log_odds_[i] = v;
  state_[i] = v > static_cast<float>(config_.occupied_log_odds) ? kOccupied : kFree;
}

void OccupancyGrid::SetLogOdds(int ix, int iy, double log_odds) {
  const int i = Index(ix, iy);
  log_odds_[i] = 0.0f;
  Update(i, static_cast<float>(log_odds));
}

void OccupancyGrid::Recentre(geometry::Vec2 centre) {
  const int n = config_.size_cells;
  const double fx = std::floor(centre.x / config_.resolution);
  const double fy = std::floor(centre.y / config_.resolution);
  if (!(std::abs(fx) < 1e9 && std::abs(fy) < 1e9)) return;
  const int new_ox = static_cast<int>(fx) - n / 2;
  const int new_oy = static_cast<int>(fy) - n / 2;
  const int dx = new_ox - origin_ix_, dy = new_oy - origin_iy_;
  if (dx == 0 && dy == 0) return;
  origin_ix_ = new_ox;
  origin_iy_ = new_oy;
  if (std::abs(dx) >= n || std::abs(dy) >= n) {
    Clear();
    return;
  }
  // New cell (ix, iy) holds old cell (ix + dx, iy + dy). Rows are visited in the order that
  // reads every source row before it is overwritten.
  const int lo = std::max(0, -dx), hi = std::min(n, n - dx);  // destination columns kept
  auto shift_row = [&](int iy) {
    float* lo_row = log_odds_.data() + static_cast<size_t>(iy) * n;
    uint8_t* st_row = state_.data() + static_cast<size_t>(iy) * n;
    const int src_iy = iy + dy;
    if (src_iy < 0 || src_iy >= n) {
      std::fill(lo_row, lo_row + n, 0.0f);
      std::fill(st_row, st_row + n, kUnknown);
      return;
    }
    const float* lo_src = log_odds_.data() + static_cast<size_t>(src_iy) * n;
    const uint8_t* st_src = state_.data() + static_cast<size_t>(src_iy) * n;
    std::memmove(lo_row + lo, lo_src + lo + dx, sizeof(float) * (hi - lo));
    std::memmove(st_row + lo, st_src + lo + dx, hi - lo);
    std::fill(lo_row, lo_row + lo, 0.0f);
    std::fill(lo_row + hi, lo_row + n, 0.0f);
    std::fill(st_row, st_row + lo, kUnknown);
    std::fill(st_row + hi, st_row + n, kUnknown);
  };
  if (dy >= 0) {
    for (int iy = 0; iy < n; ++iy) shift_row(iy);
  } else {
    for (int iy = n - 1; iy >= 0; --iy) shift_row(iy);
  }
}

// The scan update, in four stages; the per-beam loops stay whole inside MarkReturns and
// TraceFreeSpace (the hot path), which are called once per scan.
void OccupancyGrid::Integrate(const geometry::Pose2& robot, const geometry::LidarSpec& layout,
                              const float* ranges) {
  const geometry::Pose2 sensor = layout.SensorPose(robot);
  if (!(std::isfinite(sensor.x) && std::isfinite(sensor.y) && std::isfinite(sensor.yaw) &&
        std::isfinite(robot.x) && std::isfinite(robot.y))) {
    return;  // no usable pose: nothing to integrate
  }
  const uint8_t scan = BeginScan(robot.Position());
  UpdateTraceStarts(layout);
  MarkReturns(sensor, layout, ranges, scan);
  TraceFreeSpace(layout.beams, scan);
}

// Re-centres the window when the robot is near its edge, and numbers the new scan.
uint8_t OccupancyGrid::BeginScan(geometry::Vec2 robot) {
  const int n = config_.size_cells;
  const int margin = n / 4;
  int rx, ry;
  if (!CellOf(robot, &rx, &ry) || rx < margin || ry < margin || rx >= n - margin ||
      ry >= n - margin) {
    Recentre(robot);
  }
  if (++scan_ == 0) {  // the stamps wrapped: forget them all
    std::fill(stamp_.begin(), stamp_.end(), 0);
    scan_ = 1;
  }
  return scan_;
}

// Sizes beams_ for the layout, and recomputes where each beam's trace starts when it changes.
void OccupancyGrid::UpdateTraceStarts(const geometry::LidarSpec& layout) {
  if (static_cast<int>(beams_.size()) < layout.beams) beams_.resize(layout.beams);
  if (layout.beams == skip_beams_ && layout.angle_increment == skip_increment_) return;
  // Beam i at level L (the trailing zero bits of i; beam 0 the top level) is traced from where
  // the fan of higher-level beams, 2^(L+1) increments apart, spreads to half a cell: closer in,
  // a traced beam passes within a quarter cell of it, so through the same cells.
  skip_beams_ = layout.beams;
  skip_increment_ = layout.angle_increment;
  trace_from_.assign(layout.beams, 0.0f);
  // The last beam is traced in full too, so the fan's far edge is covered like its first.
  for (int i = 1; i < layout.beams - 1 && layout.angle_increment > 0.0; ++i) {
    int level = 0;
    while (((i >> level) & 1) == 0) ++level;
    const double from =
        0.25 * config_.resolution / (std::ldexp(1.0, level) * layout.angle_increment);
    trace_from_[i] = from < 0.5 * config_.resolution ? 0.0f : static_cast<float>(from);
  }
}

// Pass 1: returns (a hit in each return's cell) and each beam's free-space segment, clipped to
// the window, into beams_. Beam directions are rotated incrementally from the first one.
void OccupancyGrid::MarkReturns(const geometry::Pose2& sensor, const geometry::LidarSpec& layout,
                                const float* ranges, uint8_t scan) {
  const int n = config_.size_cells;
  const double inv_res = 1.0 / config_.resolution;
  const double sx = sensor.x / config_.resolution - origin_ix_;  // window cell coordinates
  const double sy = sensor.y / config_.resolution - origin_iy_;
  const double hi = n - 1e-6;  // clip box: cell coordinates in [0, n)
  const double no_return_range = std::min(config_.max_trace_range, layout.range_max);
  const float hit = static_cast<float>(config_.hit_log_odds);
  const double a0 = sensor.yaw + layout.angle_min;
  double c = std::cos(a0), s = std::sin(a0);
  const double cd = std::cos(layout.angle_increment), sd = std::sin(layout.angle_increment);
  for (int i = 0; i < layout.beams; ++i) {
    if (i > 0) {
      const double nc = c * cd - s * sd;
      s = s * cd + c * sd;
      c = nc;
      if ((i & 63) == 0) {  // bound the drift of the incremental rotation
        const double a = a0 + layout.angle_increment * i;
        c = std::cos(a);
        s = std::sin(a);
      }
    }
    BeamEnd& b = beams_[i];
    b.trace = false;
    const double r = ranges[i];
    if (!(r >= layout.range_min)) continue;  // below range_min, NaN
    const bool is_return = r <= layout.range_max;
    double trace_range = no_return_range;
    if (is_return) {
      const double hx = sx + c * r * inv_res, hy = sy + s * r * inv_res;
      if (hx >= 0.0 && hy >= 0.0 && hx < n && hy < n) {
        const int cell = static_cast<int>(hy) * n + static_cast<int>(hx);
        if (stamp_[cell] != scan) {
          stamp_[cell] = scan;
          Update(cell, hit);
        }
      }
      trace_range = std::min(r, config_.max_trace_range);
    }
    const double from = trace_from_[i];
    if (from >= trace_range) continue;
    double x0 = sx + c * from * inv_res, y0 = sy + s * from * inv_res;
    double x1 = sx + c * trace_range * inv_res, y1 = sy + s * trace_range * inv_res;
    bool end_clipped = false;
    if (!ClipSegment(hi, &x0, &y0, &x1, &y1, &end_clipped)) continue;
    b.trace = true;
    b.hit_at_end = is_return && r <= config_.max_trace_range && !end_clipped;
    b.x0 = x0;
    b.y0 = y0;
    b.x1 = x1;
    b.y1 = y1;
  }
}

// Pass 2: free space along each beam: every cell the segment crosses, in the order it crosses
// them (a supercover DDA on fixed-point coordinates, so the decisions are exact and the walk
// ends in the end cell after |dx| + |dy| steps), skipping cells already changed this scan.
void OccupancyGrid::TraceFreeSpace(int beams, uint8_t scan) {
  const int n = config_.size_cells;
  const float miss = static_cast<float>(config_.miss_log_odds);
  // Locals, not members: the byte stores below could alias them and force reloads.
  uint8_t* stamp = stamp_.data();
  float* log_odds = log_odds_.data();
  uint8_t* states = state_.data();
  const float lo_min = static_cast<float>(config_.min_log_odds);  // a miss only lowers
  const float occupied = static_cast<float>(config_.occupied_log_odds);
  for (int i = 0; i < beams; ++i) {
    const BeamEnd& b = beams_[i];
    if (!b.trace) continue;
    constexpr int kFrac = 12;  // 1/4096 cell: coordinates < 2^25, products < 2^50
    constexpr int64_t kOne = int64_t{1} << kFrac;
    // Rounded to the fixed-point grid (the coordinates are >= 0 after clipping).
    auto fixed = [](double v) { return static_cast<int64_t>(v * kOne + 0.5); };
    const int64_t X0 = fixed(b.x0), Y0 = fixed(b.y0), X1 = fixed(b.x1), Y1 = fixed(b.y1);
    const int x0 = std::min(static_cast<int>(X0 >> kFrac), n - 1);
    const int y0 = std::min(static_cast<int>(Y0 >> kFrac), n - 1);
    const int x1 = std::min(static_cast<int>(X1 >> kFrac), n - 1);
    const int y1 = std::min(static_cast<int>(Y1 >> kFrac), n - 1);
    const int64_t adx = X1 >= X0 ? X1 - X0 : X0 - X1;
    const int64_t ady = Y1 >= Y0 ? Y1 - Y0 : Y0 - Y1;
    // Distances to the first cell boundary crossed on each axis.
    const int64_t to_x = X1 >= X0 ? ((int64_t{x0} + 1) << kFrac) - X0 : X0 - (int64_t{x0} << kFrac);
    const int64_t to_y =
        ady == 0 ? kOne
                 : (Y1 >= Y0 ? ((int64_t{y0} + 1) << kFrac) - Y0 : Y0 - (int64_t{y0} << kFrac));
    // e > 0 <=> the next x boundary comes before the next y boundary (to_x / adx < to_y / ady).
    int64_t e = to_y * adx - to_x * ady;
    const int64_t e_x = kOne * ady, e_y = kOne * adx;
    const int step_x = X1 >= X0 ? 1 : -1;
    const int step_y = Y1 >= Y0 ? n : -n;
    const int count = std::abs(x1 - x0) + std::abs(y1 - y0) + (b.hit_at_end ? 0 : 1);
    int cell = y0 * n + x0;
    // The walk's own cell coordinates: a segment ending on the window's edge can round its
    // last steps outside it, and those must stop the walk, not write past the grid.
    int ix = x0, iy = y0;
    const int step_iy = Y1 >= Y0 ? 1 : -1;
    for (int k = 0; k < count; ++k) {
      if (stamp[cell] != scan) {
        stamp[cell] = scan;
        const float v = std::max(log_odds[cell] + miss, lo_min);
        log_odds[cell] = v;
        states[cell] = v > occupied ? kOccupied : kFree;
      }
      const bool take_x = e > 0;
      if (take_x) {
        ix += step_x;
      } else {
        iy += step_iy;
      }
      if (ix < 0 || iy < 0 || ix >= n || iy >= n) break;
      cell += take_x ? step_x : step_y;
      e += take_x ? -e_x : e_y;
    }
  }
}

}  // namespace mirage::navigation
