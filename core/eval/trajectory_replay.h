#ifndef MIRAGE_CORE_EVAL_TRAJECTORY_REPLAY_H_
#define MIRAGE_CORE_EVAL_TRAJECTORY_REPLAY_H_

#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/sim/barn_metric.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "core/sim/robot_outline.h"

namespace mirage::eval {

// Parses a trajectory in the exchange format of data/barn/README.md: the header
// "t,x,y,yaw", then one row of four finite numbers per line (seconds from the start of the run,
// world frame metres, radians), t strictly increasing, at least one row. CRLF line ends and one
// final newline are accepted; anything else (a blank line, a missing or extra field, a bad
// number) is InvalidArgument naming 'name' and the line.
absl::StatusOr<std::vector<sim::TrajectoryPoint>> ParseTrajectoryCsv(absl::string_view text,
                                                                     absl::string_view name);
// Reads and parses a trajectory file (errors name the path).
absl::StatusOr<std::vector<sim::TrajectoryPoint>> ReadTrajectoryCsv(const std::string& path);

// How a trajectory is judged: the robot's collision outline (the whole Jackal, chassis and
// wheels, by default) and where the BARN timer starts.
struct ReplayConfig {
  sim::RobotOutline collision_outline = sim::JackalOutline(sim::OutlineKind::kJackal);
  double timer_start_distance = 0.1;  // metres from the world's start
};

// The BARN outcome of a trajectory, derived from the poses alone.
struct ReplayResult {
  bool success = false;
  bool collision = false;
  bool timeout = false;
  bool incomplete = false;    // the trajectory ends with no event before the time limit
  double time = 0.0;          // seconds on the BARN timer when the run ended (or at the last row)
  double score = 0.0;         // 2-8 clip
  double score_4_8 = 0.0;     // 4-8 clip
  size_t end_row = 0;         // the point (0-based) at which the run ended
  size_t rows_after_end = 0;  // points after end_row (a simulator writes none)
};

// Re-judges 'trajectory' in 'world' as the simulator does, row by row: the timer starts at the
// first row timer_start_distance from world.start; the run ends at the first row where any part of
// the outline touches a cylinder (collision) or the centre is within goal_tolerance of the goal
// (success). An end at or past time_limit on the timer (the run clock while the timer has not
// started) is a timeout instead, and so is a trajectory that stops without an event once the limit
// (less the file's 0.1 ms time resolution) has passed; one that stops sooner is 'incomplete'.
ReplayResult ReplayTrajectory(const sim::BarnWorld& world,
                              const std::vector<sim::TrajectoryPoint>& trajectory,
                              const ReplayConfig& config);

}  // namespace mirage::eval

#endif  // MIRAGE_CORE_EVAL_TRAJECTORY_REPLAY_H_
