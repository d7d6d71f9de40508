#ifndef MIRAGE_CORE_NAVIGATION_GRID_PLANNER_H_
#define MIRAGE_CORE_NAVIGATION_GRID_PLANNER_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/geometry/pose.h"
#include "core/navigation/occupancy_grid.h"

namespace mirage::navigation {

// A* on an occupancy grid's configuration space for a robot treated as a disc. Unknown cells
// are free (with an optional extra cost).
//
// Lethal test: a cell is lethal when it is occupied, or when its centre is closer than
// robot_radius - resolution / 2 to the centre of an occupied cell. An occupied cell only says
// that a return fell somewhere inside it, so its centre stands for a surface up to half a cell
// nearer; taking that half cell back keeps a BARN gap of 3 free cells (0.45 m between 0.075 m
// cylinders at 0.15 m spacing) open at every alignment of the grid to the cylinders with the
// defaults (the gap's middle cell is then >= 0.20 m from the occupied cell centres on both
// sides, the lethal distance is 0.195 m), while 2-cell gaps (0.30 m) stay closed. The price is
// a weaker guarantee: a path point lies in a non-lethal cell and a surface in an occupied one,
// so the true clearance is only bounded by the distance between two such cells' squares,
// 0.141 m in the worst (diagonal) case with the defaults and 0.15 m along the axes. In practice
// the inflation cost keeps paths centred: a robot following the path through all 200 shipped
// BARN worlds stays >= 0.225 m from every cylinder (navigator_test).
//
// Inflation: a free cell at distance d (metres, cell centre to occupied cell centre) costs
// inflation_weight * (inflation_radius - d) / (inflation_radius - lethal distance) extra per
// cell of travel when d < inflation_radius: inflation_weight at the lethal edge, falling
// linearly to 0, so paths keep to the middle of gaps.
struct GridPlannerConfig {
  double robot_radius = 0.22;      // metres: the footprint's half-width plus a margin
  double inflation_radius = 0.55;  // metres, >= robot_radius
  double inflation_weight = 3.0;   // extra cost per cell at the lethal edge, decaying outwards
  double unknown_cost = 0.0;       // extra cost per unknown cell
  double path_spacing = 0.05;      // metres between points of the returned path

  // InvalidArgument naming the field unless all are finite, robot_radius > 0,
  // inflation_radius >= robot_radius, inflation_weight >= 0, unknown_cost >= 0,
  // path_spacing > 0.
  absl::Status Validate() const;
};

// Plans paths on an OccupancyGrid. Holds scratch memory, sized on the first plan on a grid of
// a given size (no allocation afterwards): one instance per thread.
class GridPlanner {
 public:
  // 'config' must be valid (Validate()).
  explicit GridPlanner(const GridPlannerConfig& config);

  // The cheapest path (8-connected without cutting lethal corners, octile heuristic, then
  // shortened by straight segments that cost no more than the grid path they replace, and
  // resampled every path_spacing) from 'start' to 'goal' (odometry frame); the first point is
  // 'start', the last 'goal' (or the point standing for it, below). A start inside lethal space is
  // allowed (the search leaves it by the cheapest way, lethal cells costing extra by depth). A goal
  // outside the window is reached through the window border cell (on a side that faces the goal)
  // that the search finds cheapest to the goal, the rest a straight line. A goal farther than four
  // window sides from the start is planned for as the point at that distance in its direction, and
  // the path ends there: its length, and so the work, is bounded by the window whatever the goal
  // (every finite goal is valid). NotFound when no path exists (also when the goal's cell is
  // lethal); InvalidArgument for a start outside the window, non-finite points, or an inflation
  // radius over 150 cells.
  absl::StatusOr<std::vector<geometry::Vec2>> Plan(const OccupancyGrid& grid, geometry::Vec2 start,
                                                   geometry::Vec2 goal);
  // The same into '*path' (replaced; its capacity is reused, so a warm planner allocates
  // nothing). '*path' is empty on error.
  absl::Status Plan(const OccupancyGrid& grid, geometry::Vec2 start, geometry::Vec2 goal,
                    std::vector<geometry::Vec2>* path);

  // True when some path point within 'lookahead' metres (along the path) of its start is lethal
  // in 'grid' now. A leading run of lethal points (the robot itself in lethal space, which Plan
  // allows leaving) is not a block; points outside the window are not checked.
  bool Blocked(const OccupancyGrid& grid, const std::vector<geometry::Vec2>& path,
               double lookahead);
  // Lethal test of one cell of 'grid' against its current contents (the rule above).
  bool Lethal(const OccupancyGrid& grid, int ix, int iy);

  const GridPlannerConfig& config() const { return config_; }

 private:
  struct HeapEntry {
    float f;  // cost so far + tie-broken heuristic
    int cell;
  };
  struct Node {
    float g;       // A* cost so far
    uint32_t tag;  // generation << 4 | closed << 3 | move from the parent (valid when seen)
  };
  // The binary min-heap on f (lazy deletion: stale entries are skipped when popped).
  void HeapPush(HeapEntry e);
  HeapEntry HeapPop();
  // Derived thresholds for a grid resolution (cached; recomputed when it changes).
  void Prepare(double resolution);
  // Squared distance (cells^2) from each cell to the nearest occupied cell, exact up to
  // radius_cells_^2 and capped at far_d2_: column distances, then a bounded row minimum
  // (linear in the cells, vectorised), skipping rows with no obstacle near.
  void DistanceTransform(const OccupancyGrid& grid);
  // Traversal cost per cell length (1 + inflation + unknown cost) of a cell, < 0 for lethal.
  float CellCost(int cell, const uint8_t* states) const;
  // Cost of the straight segment a -> b (window cell coordinates), or < 0 when it touches a
  // lethal cell.
  double SegmentCost(double ax, double ay, double bx, double by, const uint8_t* states) const;
  void BuildPath(const OccupancyGrid& grid, geometry::Vec2 start, geometry::Vec2 goal,
                 bool goal_inside, std::vector<geometry::Vec2>* path);
  // Plan's stages: sizing the scratch and starting a node generation (returns its tag), the A*
  // search (the end cell, or -1), and the parent walk back into cells_.
  struct SearchGoal;  // the goal cell or the exit sides, and the heuristic (grid_planner.cc)
  uint32_t BeginSearch(int n);
  int Search(const OccupancyGrid& grid, const SearchGoal& goal, int start_cell, uint32_t seen);
  void TraceCells(int n, int start_cell, int end_cell);

  GridPlannerConfig config_;
  // Per-resolution constants.
  double prepared_resolution_ = -1.0;
  int radius_cells_ = 0;                // inflation reach, cells
  int far_d2_ = 0;                      // (radius_cells_ + 1)^2: "far"
  int lethal_d2_ = 0;                   // lethal iff d2 < lethal_d2_ (or occupied)
  std::vector<float> cost_of_d2_;       // extra cost factor per squared distance, -1: lethal
  std::vector<int> lethal_offsets_dx_;  // the lethal disc as cell offsets, for Blocked
  std::vector<int> lethal_offsets_dy_;
  // Scratch sized to the grid.
  int n_ = 0;
  std::vector<uint16_t> d2_;   // squared distances (cells^2)
  std::vector<uint16_t> row_;  // one padded row of squared column distances
  std::vector<Node> nodes_;    // per cell; valid when its generation is this plan's
  uint32_t generation_ = 0;
  std::vector<HeapEntry> heap_;           // binary heap (lazy deletion)
  std::vector<int> cells_;                // the grid path, start to end
  std::vector<float> cells_g_;            // its cost so far
  std::vector<geometry::Vec2> vertices_;  // the shortened path
};

}  // namespace mirage::navigation

#endif  // MIRAGE_CORE_NAVIGATION_GRID_PLANNER_H_
