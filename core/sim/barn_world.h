#ifndef MIRAGE_CORE_SIM_BARN_WORLD_H_
#define MIRAGE_CORE_SIM_BARN_WORLD_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"

namespace mirage::sim {

// One BARN benchmark world (data/barn/README.md): a grid of cells, each '#' a cylinder of
// obstacle_radius at the cell centre, plus the containment walls shared by all worlds. World
// frame, metres; cell (r, c) has its centre at cell00 + resolution * (r, c) (rows along +x).
struct BarnWorld {
  int index = 0;
  int rows = 0;
  int cols = 0;
  double resolution = 0.0;
  geometry::Vec2 cell00;
  double obstacle_radius = 0.0;
  geometry::Pose2 start;
  geometry::Vec2 goal;
  double goal_tolerance = 0.0;              // metres
  double time_limit = 0.0;                  // seconds
  double path_length_official = 0.0;        // metres, as the challenge computes it
  double optimal_time_official = 0.0;       // seconds (path length / 2 m/s): OT of the score
  std::vector<std::string> grid;            // rows x cols of '#' and '.'
  std::vector<std::pair<int, int>> path;    // reference A* path, (row, col) cells
  std::vector<geometry::Circle> obstacles;  // every '#' cell, then the containment walls

  geometry::Vec2 CellCentre(int row, int col) const {
    return {cell00.x + resolution * row, cell00.y + resolution * col};
  }
  bool Occupied(int row, int col) const { return grid[row][col] == '#'; }
};

// The containment-wall file: '#' comments, then "x y" per line (centres, metres).
absl::StatusOr<std::vector<geometry::Vec2>> ParseContainmentWalls(absl::string_view text,
                                                                  absl::string_view name);

// Parses a world file. Every key the format defines is understood, informational ones are
// skipped, and anything else - an unknown key, a bad number, a grid row of the wrong width or
// with other characters, a path cell outside the grid, a missing 'end' (a truncated file) - is
// InvalidArgument naming 'name' and the line. 'walls' (radius obstacle_radius) are appended to
// the obstacles.
absl::StatusOr<BarnWorld> ParseBarnWorld(absl::string_view text, absl::string_view name,
                                         const std::vector<geometry::Vec2>& walls);

// Reads and parses a world file and the containment walls file.
absl::StatusOr<BarnWorld> LoadBarnWorld(const std::string& world_path,
                                        const std::string& walls_path);

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_BARN_WORLD_H_
