#ifndef MIRAGE_CORE_EVAL_CLOSED_LOOP_H_
#define MIRAGE_CORE_EVAL_CLOSED_LOOP_H_

#include <cstdint>
#include <string>

#include "core/eval/link_loop.h"
#include "core/navigation/navigator.h"
#include "core/planning/planner.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"

namespace mirage::eval {

// How a planner is driven through one world: the simulator's settings and the robot-side
// navigation (rolling map and global path) that feeds the planner's requests. The episode's
// seed is replaced by the run's seed.
struct ClosedLoopConfig {
  sim::EpisodeConfig episode;
  navigation::NavigatorConfig navigator;
  bool global_path = true;  // send the navigator's path in each request (else the goal only)
  double max_speed = 0.0;   // PlanInput::max_speed, m/s (0: the planner's own)
  LinkSimConfig link;       // between the robot and the planner (none: called in the loop)
};

// The number of planning::Mode values (RunRecord::mode_counts is indexed by the enum).
inline constexpr int kModeCount = 5;

// One run's record: the BARN outcome plus how the planner behaved.
struct RunRecord {
  int world = 0;  // BarnWorld::index
  uint64_t seed = 0;
  sim::EpisodeResult result;  // outcome, BARN time and score, the sub-step trajectory
  int cycles = 0;             // control cycles (Plan() calls)
  int plan_errors = 0;        // cycles whose Plan() failed or gave a non-finite command
                              // (the robot was stopped)
  std::string first_error;
  int mode_counts[kModeCount] = {0, 0, 0, 0, 0};  // cycles per planning::Mode
  double compute_us_p50 = 0.0;  // Plan() wall time per cycle, microseconds (nearest rank)
  double compute_us_p99 = 0.0;
  double path_length = 0.0;  // metres driven (along the sub-step trajectory)
  int stuck_cycles = 0;      // cycles on which the navigator reported no progress
  int stuck_events = 0;      // times the navigator went from making progress to stuck
  int no_path_cycles = 0;    // cycles on which the navigator had no global path
  LinkStats link;            // what the link did (all zero without one)
};

// Runs 'planner' from the world's start to its goal with the simulator seeded by 'seed'. Every
// cycle the simulated scan and odometry (world frame = odometry frame) go through a Navigator
// of its own, become a PlanInput in the robot frame (the episode's LiDAR layout, goal and
// path transformed, the measured velocity, the previous cycle's state bytes) and the command
// goes to the robot. A failed Plan() (or a non-finite command) is counted, stops the robot that
// cycle and clears the state bytes (the next request starts afresh). A stuck navigator is only
// counted: recovery is the planner's job. With a link (config.link), the requests and answers
// cross it in simulation time as the robot bridge's would (link_loop.h).
RunRecord RunClosedLoop(const sim::BarnWorld& world, const planning::Planner& planner,
                        const ClosedLoopConfig& config, uint64_t seed);

}  // namespace mirage::eval

#endif  // MIRAGE_CORE_EVAL_CLOSED_LOOP_H_
