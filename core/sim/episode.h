#ifndef MIRAGE_CORE_SIM_EPISODE_H_
#define MIRAGE_CORE_SIM_EPISODE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/common/rng.h"
#include "core/geometry/footprint.h"
#include "core/geometry/lidar_spec.h"
#include "core/robot/unicycle.h"
#include "core/sim/barn_metric.h"
#include "core/sim/barn_world.h"
#include "core/sim/lidar_simulator.h"
#include "core/sim/robot_model.h"
#include "core/sim/robot_outline.h"

namespace mirage::sim {

// What the robot senses at one control step: the scan from where it truly is, and its
// odometry (the world frame at the start is the odometry frame; the kinematic model's
// odometry is the truth, the physics model's drifts).
struct Observation {
  double t = 0.0;             // seconds since the run started
  std::vector<float> ranges;  // the scan; +inf for no return
  geometry::Pose2 pose;       // odometry
  robot::Twist velocity;      // odometry
  geometry::Vec2 goal;        // the goal in the odometry frame
};

// A planner under test: the command for one observation.
using Controller = std::function<robot::Twist(const Observation&)>;

// How a run is simulated. Every control_period the controller is asked for a command; the
// robot follows it for the period in 'substeps' slices. The robot is 'robot_model' when set
// (the MuJoCo Jackal: sim/physics_model.h), else the kinematic unicycle within 'limits' whose
// collision outline (the whole Jackal by default: chassis and wheels) is checked against every
// cylinder after each slice (0.5 cm apart at 1 m/s with the defaults, so fast motion cannot
// pass through a 15 cm cylinder).
struct EpisodeConfig {
  double control_period = 0.05;
  int substeps = 10;
  RobotOutline collision_outline = JackalOutline(OutlineKind::kJackal);
  robot::Limits limits;
  RobotModelFactory robot_model;  // empty: the kinematic unicycle
  geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(30.0);
  double lidar_noise_std = 0.001;
  double timer_start_distance = 0.1;  // the BARN timer starts once the robot moved this far
  uint64_t seed = 1;

  absl::Status Validate() const;
};

// One row of a trajectory (the exchange format of data/barn/README.md).
struct TrajectoryPoint {
  double t = 0.0;  // seconds from the start of the run
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// A run's outcome under the BARN protocol: success = within goal_tolerance of the goal
// without contact before time_limit seconds on the timer; any contact ends the run as a
// collision; the limit passing is a timeout. 'time' is on the BARN timer (from the moment the
// robot is timer_start_distance from the start).
struct EpisodeResult {
  bool success = false;
  bool collision = false;
  bool timeout = false;
  double time = 0.0;
  double score = 0.0;      // 2-8 clip (2024 rules)
  double score_4_8 = 0.0;  // 4-8 clip (2022-2023 rules)
  int steps = 0;
  std::vector<TrajectoryPoint> trajectory;  // every sub-step
};

// One run, a control period at a time: the steppable form of RunEpisode. Each step the robot
// is observed (Observe) and then driven for one control_period with a command (Step); the
// sub-steps, collision checks and BARN timer are RunEpisode's, and so is the order of the
// random draws (one noisy scan per step), so a loop of Observe/Step gives RunEpisode's result
// bit for bit. Not thread-safe.
class Episode {
 public:
  // The robot at the world's start, at rest, t = 0. 'config' is used as given (see Validate).
  Episode(BarnWorld world, const EpisodeConfig& config);

  // What the robot senses now (t, scan, pose, velocity, goal). The scan is drawn once per
  // step, on the first call (or by Step if Observe was not called), so calling it again
  // before the next Step returns the same observation.
  const Observation& Observe();
  // Follows 'command' for one control_period (within the limits, in sub-steps, each checked
  // for contact and the goal) and ends the run on success, collision or timeout. Does nothing
  // once done().
  void Step(const robot::Twist& command);
  // The same, but the robot goes on with 'before' for the first 'switch_substep' sub-steps
  // (a command that arrives during the period: a planner across a link).
  void Step(const robot::Twist& before, int switch_substep, const robot::Twist& command);
  // The first sub-step of a command that arrives 's' seconds into the period (the next
  // sub-step boundary at or after it; substeps() when it arrives after the period).
  int SubstepAt(double s) const;
  // Sub-steps per control period and their length, seconds.
  int substeps() const { return config_.substeps; }
  double substep_s() const { return dt_; }

  bool done() const { return done_; }
  // The outcome once done(); before that the steps and trajectory so far (every sub-step).
  const EpisodeResult& result() const { return result_; }
  double t() const { return t_; }                              // seconds since the run started
  geometry::Pose2 pose() const { return robot_->TruePose(); }  // the truth
  robot::Twist velocity() const { return robot_->OdometryVelocity(); }  // as measured
  const BarnWorld& world() const { return world_; }
  const EpisodeConfig& config() const { return config_; }

 private:
  double OnTimer() const { return timer_start_ < 0.0 ? 0.0 : t_ - timer_start_; }
  void Finish(bool success, bool collision, bool timeout);

  BarnWorld world_;
  EpisodeConfig config_;
  common::Rng rng_;
  LidarSimulator lidar_;
  std::unique_ptr<RobotModel> robot_;
  double dt_;                  // sub-step, seconds
  double t_ = 0.0;             // the sum of the sub-steps so far
  double timer_start_ = -1.0;  // t at which the BARN timer started; < 0: not started
  bool observed_ = false;      // 'observation_' is of the current step
  bool done_ = false;
  Observation observation_;
  EpisodeResult result_;
};

// Runs 'controller' from the world's start to its goal (an Episode observed and stepped until
// it is done).
EpisodeResult RunEpisode(const BarnWorld& world, const EpisodeConfig& config,
                         const Controller& controller);

// Writes the trajectory as CSV with the header "t,x,y,yaw", atomically.
absl::Status WriteTrajectoryCsv(const std::string& path,
                                const std::vector<TrajectoryPoint>& trajectory);

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_EPISODE_H_
