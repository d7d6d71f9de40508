#ifndef MIRAGE_ROBOT_BRIDGE_REALTIME_SIM_LOOP_H_
#define MIRAGE_ROBOT_BRIDGE_REALTIME_SIM_LOOP_H_

// The transport-free part of a simulated robot behind topics (mirage-ros-sim, mirage-ros2-sim,
// the tests' Fast DDS peer): a sim::Episode on a BARN world stepped in real time, with the
// newest velocity command held as a base's watchdog holds it. The transport publishes each
// period's observation and hands in the commands it receives.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/robot/unicycle.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "proto/convert/sim_model.h"

namespace mirage::robot_bridge {

// The simulation a simulated robot runs (its flags).
struct RealtimeSimOptions {
  std::string world = "1";     // a BARN world number (of data/barn, or $MIRAGE_BARN_DIR) or file
  std::string walls;           // empty: beside the world's folder
  double rate_hz = 20.0;       // physics steps and sensor messages per second
  double cmd_timeout_s = 0.5;  // a command is held this long, then the base stops on its own
  uint64_t seed = 1;           // LiDAR noise
  std::string trajectory_out;  // the run's trajectory CSV, when not empty
  proto_convert::SimModelOptions sim_model;
};

// A BARN world stepped in real time. Lifecycle: Create (loads the world, checks the options),
// then Run once (the transport's publish and poll called every period), then Report.
class RealtimeSimLoop {
 public:
  // InvalidArgument or the world loader's error (the file named).
  static absl::StatusOr<std::unique_ptr<RealtimeSimLoop>> Create(const RealtimeSimOptions& options);

  const sim::BarnWorld& world() const { return episode_.world(); }
  const sim::EpisodeConfig& config() const { return config_; }
  const RealtimeSimOptions& options() const { return options_; }

  // A velocity command arrived (thread-safe: a transport's receive thread may call it). A
  // non-finite command counts as zero.
  void OnCommand(const robot::Twist& cmd);
  int64_t commands() const;

  // Every period: 'poll' (the transport takes what arrived, calling OnCommand), one step of
  // the episode with the held command (the run's clock starts at the first command, so a slow
  // start does not eat into the world's time limit; a command older than cmd_timeout_s is
  // zero), then 'publish' with the observation. Until the episode ends or 'keep_going' returns
  // false. A period more than one period late is skipped, not rushed (counted as an overrun).
  void Run(const std::function<bool()>& keep_going, const std::function<void()>& poll,
           const std::function<void(const sim::Observation&)>& publish);

  // After Run: prints "<program>: world N: <outcome> ..." and writes the trajectory (its error
  // returned). Sets exit_code(): 0 reached the goal, 2 collided, 3 timed out, 4 stopped before
  // the end.
  absl::Status Report(const char* program);
  int exit_code() const { return exit_code_; }
  bool done() const { return episode_.done(); }

 private:
  using Clock = std::chrono::steady_clock;
  RealtimeSimLoop(const RealtimeSimOptions& options, sim::BarnWorld world,
                  const sim::EpisodeConfig& config);

  // The command to step with now: the newest, or zero when it is older than the timeout.
  robot::Twist HeldCommand(Clock::time_point now, bool* any) const;

  const RealtimeSimOptions options_;
  const sim::EpisodeConfig config_;
  sim::Episode episode_;
  mutable std::mutex mutex_;  // guards the three below
  robot::Twist command_;
  Clock::time_point received_;
  int64_t commands_ = 0;
  int64_t overruns_ = 0;
  int exit_code_ = 0;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_REALTIME_SIM_LOOP_H_
