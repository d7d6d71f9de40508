#ifndef MIRAGE_CORE_NAVIGATION_OCCUPANCY_GRID_H_
#define MIRAGE_CORE_NAVIGATION_OCCUPANCY_GRID_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"

namespace mirage::navigation {

// A square window of log-odds occupancy cells in the odometry frame that follows the robot.
struct GridConfig {
  double resolution = 0.05;     // metres per cell
  int size_cells = 400;         // cells per side (20 m at the default resolution)
  double hit_log_odds = 0.85;   // added to the cell of a return
  double miss_log_odds = -0.4;  // added to each cell a beam passes through
  double min_log_odds = -2.0;   // clamps, so a cell can change its mind
  double max_log_odds = 3.5;
  double occupied_log_odds = 0.5;  // above: occupied
  double max_trace_range = 8.0;    // beams are traced (free space) only this far, metres

  // InvalidArgument naming the field unless: resolution > 0, 8 <= size_cells <= 8192,
  // hit > 0 > miss, min < occupied < max with min < 0 < max, max_trace_range > 0 (all finite).
  absl::Status Validate() const;
};

// A rolling occupancy grid built from scans and odometry. Cells never observed are unknown.
// The window re-centres on the robot (in whole cells, so cell contents keep their place in the
// world) when the robot comes within a quarter of the size of an edge; cells that leave the
// window are forgotten. Cells are aligned to the odometry frame: cell (ix, iy) of the window
// covers world cell (origin_ix + ix, origin_iy + iy), i.e. [k * resolution, (k+1) * resolution)
// on each axis. Allocates only in the constructor (and on a scan with more beams than before).
class OccupancyGrid {
 public:
  // Per-cell state as cells() stores it.
  enum CellState : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

  // 'config' must be valid (Validate()). The window starts centred on the origin.
  explicit OccupancyGrid(const GridConfig& config);

  // Integrates one scan taken with the robot at 'robot' (odometry frame); re-centres first if
  // the robot is near an edge. 'ranges' holds layout.beams values in the sensor convention of
  // planning::Scan: +inf or > range_max is no return (free along the beam up to
  // min(max_trace_range, range_max)), < range_min or NaN is discarded. A return marks its cell
  // (hit) even beyond max_trace_range, and the cells before it free up to max_trace_range.
  // Free space: the cells a beam crosses, found exactly (sub-cell geometry). Near the sensor,
  // where beams are denser than cells, a beam is traced only from where its neighbours have
  // spread apart (half a cell between traced beams), so each cell whose centre lies in the fan
  // is still crossed by a traced beam but is walked over a few times instead of dozens.
  // A non-finite pose is ignored.
  // Each cell changes at most once per scan and a hit wins over a miss, so a cell that one beam
  // ends in and a neighbouring beam grazes stays occupied, and the many beams crossing a cell
  // near the sensor count as one observation.
  void Integrate(const geometry::Pose2& robot, const geometry::LidarSpec& layout,
                 const float* ranges);
  // Moves the window so that 'centre' is near its middle (Integrate calls it when needed).
  void Recentre(geometry::Vec2 centre);
  // Forgets everything (the window stays where it is).
  void Clear();
  // Sets one cell's log-odds (clamped) and marks it known: maps from elsewhere, and tests.
  void SetLogOdds(int ix, int iy, double log_odds);

  int size() const { return config_.size_cells; }
  double resolution() const { return config_.resolution; }
  // World position of cell (0, 0)'s lower-left corner.
  geometry::Vec2 origin() const;
  // The cell containing 'p'; false when outside the window.
  bool CellOf(geometry::Vec2 p, int* ix, int* iy) const;
  geometry::Vec2 CellCentre(int ix, int iy) const;
  // Cell accessors; (ix, iy) must be inside the window.
  bool Occupied(int ix, int iy) const { return state_[Index(ix, iy)] == kOccupied; }
  bool Known(int ix, int iy) const { return state_[Index(ix, iy)] != kUnknown; }
  float LogOdds(int ix, int iy) const { return log_odds_[Index(ix, iy)]; }
  // Occupied cell at 'p'; false outside the window or unknown.
  bool OccupiedAt(geometry::Vec2 p) const;
  // All cell states (CellState), size() * size(), row-major by iy: index iy * size() + ix.
  const uint8_t* cells() const { return state_.data(); }
  // World cell index of window cell (0, 0).
  int origin_ix() const { return origin_ix_; }
  int origin_iy() const { return origin_iy_; }
  const GridConfig& config() const { return config_; }

 private:
  int Index(int ix, int iy) const { return iy * config_.size_cells + ix; }
  // Adds 'delta' to cell 'i' (clamped) and updates its state.
  void Update(int i, float delta);
  // Integrate's stages: re-centre and number the scan; size beams_ and refresh trace_from_ for
  // the layout; pass 1 (hits, and each beam's segment into beams_); pass 2 (free cells).
  uint8_t BeginScan(geometry::Vec2 robot);
  void UpdateTraceStarts(const geometry::LidarSpec& layout);
  void MarkReturns(const geometry::Pose2& sensor, const geometry::LidarSpec& layout,
                   const float* ranges, uint8_t scan);
  void TraceFreeSpace(int beams, uint8_t scan);

  GridConfig config_;
  int origin_ix_ = 0, origin_iy_ = 0;  // world cell index of window cell (0, 0)
  std::vector<float> log_odds_;        // size*size, row-major by iy
  std::vector<uint8_t> state_;         // CellState per cell
  // Per-scan bookkeeping: the scan number that last changed each cell (wraps at 255, then
  // cleared), and each beam's end point in window cell coordinates.
  std::vector<uint8_t> stamp_;
  uint8_t scan_ = 0;
  struct BeamEnd {
    double x0, y0, x1, y1;  // traced segment, window cell coordinates (cells, not metres)
    bool trace;             // false: nothing to trace (discarded or outside the window)
    bool hit_at_end;        // the trace ends in the return's cell (that cell is not freed)
  };
  std::vector<BeamEnd> beams_;
  // Per beam, where its free-space trace starts (metres from the sensor; see Integrate).
  std::vector<float> trace_from_;
  int skip_beams_ = -1;
  double skip_increment_ = 0.0;
};

}  // namespace mirage::navigation

#endif  // MIRAGE_CORE_NAVIGATION_OCCUPANCY_GRID_H_
