#ifndef MIRAGE_ROBOT_BRIDGE_SIM_ROBOT_H_
#define MIRAGE_ROBOT_BRIDGE_SIM_ROBOT_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "robot_bridge/robot_backend.h"

namespace mirage::robot_bridge {

// How the simulated robot runs.
struct SimRobotOptions {
  sim::EpisodeConfig episode;  // physics, LiDAR, limits and seed (as `mirage eval` uses them)
  // Pace the physics by the wall clock (the clock starts at the first Now(), WaitUntil() or
  // Latest*() call), real_time_factor sim seconds per wall second; otherwise as fast as asked.
  bool real_time = false;
  double real_time_factor = 1.0;
  // Fault injection: no new scan (odometry) is published once sim time passes this many
  // seconds, so the latest stamp stops advancing; < 0: never. The physics goes on.
  double scan_dropout_after_s = -1.0;
  double odom_dropout_after_s = -1.0;

  // InvalidArgument for a bad episode config or a real_time_factor that is not > 0.
  absl::Status Validate() const;
};

// The built-in 2-D simulator as a robot (a sim::Episode on a BARN world): Now() is sim time,
// the physics advances one control period at a time with the last command, and each step
// publishes a fresh scan (layout = episode.lidar, stamp = sim time) and odometry (the world
// frame is the odometry frame). The goal is the world's, sequence 1. The run is Finished()
// once the episode ends (success, collision or timeout) and result() holds the outcome.
//
// Driving it with "latest scan/odometry -> controller -> SendCommand -> WaitUntil(Now() +
// period)" gives sim::RunEpisode's result with the same controller and seed, bit for bit.
// Called from one thread, except RequestStop().
class SimRobot : public RobotBackend {
 public:
  // InvalidArgument for bad options.
  static absl::StatusOr<std::unique_ptr<SimRobot>> Create(sim::BarnWorld world,
                                                          const SimRobotOptions& options);
  // Loads the world file and the containment walls (sim::LoadBarnWorld errors), then Create.
  static absl::StatusOr<std::unique_ptr<SimRobot>> FromWorldFile(const std::string& world_path,
                                                                 const std::string& walls_path,
                                                                 const SimRobotOptions& options);

  std::string Name() const override;  // "sim (BARN world N)"

  // Sim time, seconds since the start (in real time, first caught up with the wall clock).
  double Now() override;
  // Advances the physics in whole control periods with the last command while sim time +
  // period / 2 <= t (so it stops on the step nearest t; in real time each step waits for its
  // wall-clock moment). Returns OK when there, or early when the episode ends during the wait;
  // Cancelled when called once Finished() or after RequestStop(); InvalidArgument for a
  // non-finite t.
  absl::Status WaitUntil(double t) override;

  std::optional<ScanReading> LatestScan() override;
  std::optional<OdometryReading> LatestOdometry() override;
  std::optional<GoalReading> LatestGoal() override;

  // Held until the next one; a non-finite component is taken as 0 (the robot's limits apply).
  void SendCommand(const robot::Twist& cmd) override;
  // From the sub-step boundary at or after 'at' (sim::Episode::SubstepAt) on, the last command
  // before it; replaced by a later SendCommand or SendCommandAt.
  void SendCommandAt(const robot::Twist& cmd, double at) override;
  void ReportGoalReached(uint64_t sequence) override;
  bool Finished() const override { return episode_.done(); }

  // Thread-safe: a WaitUntil in progress (or the next one) returns Cancelled.
  void RequestStop() ABSL_LOCKS_EXCLUDED(stop_mutex_);

  // The episode's outcome once Finished(); before that the steps and trajectory so far.
  const sim::EpisodeResult& result() const { return episode_.result(); }
  const sim::BarnWorld& world() const { return episode_.world(); }
  const SimRobotOptions& options() const { return options_; }
  double period() const { return options_.episode.control_period; }
  const robot::Twist& last_command() const { return command_; }
  // The sequence last passed to ReportGoalReached (0: never).
  uint64_t goal_reached_sequence() const { return goal_reached_sequence_; }

 private:
  SimRobot(sim::BarnWorld world, const SimRobotOptions& options);

  void StepOnce();  // one control period, then publish the new readings
  void Publish();
  // Real time: the wall clock's origin (set once), and stepping up to the wall clock.
  std::chrono::steady_clock::time_point WallAt(double sim_t);
  void CatchUp();
  // Sleeps until 'when' unless RequestStop() is called; false when stopped.
  bool SleepUntil(std::chrono::steady_clock::time_point when) ABSL_LOCKS_EXCLUDED(stop_mutex_);
  bool stop_requested() ABSL_LOCKS_EXCLUDED(stop_mutex_);

  SimRobotOptions options_;
  sim::Episode episode_;
  robot::Twist command_;
  struct Pending {
    robot::Twist cmd;
    double at = 0.0;
  };
  std::optional<Pending> pending_;  // SendCommandAt's, until its time comes
  std::optional<ScanReading> scan_;
  std::optional<OdometryReading> odom_;
  uint64_t goal_reached_sequence_ = 0;
  std::optional<std::chrono::steady_clock::time_point> wall_origin_;  // real time: sim t = 0

  absl::Mutex stop_mutex_;  // waited on (Await) by SleepUntil
  bool stop_ ABSL_GUARDED_BY(stop_mutex_) = false;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_SIM_ROBOT_H_
