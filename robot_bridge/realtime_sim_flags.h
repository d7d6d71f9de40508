#ifndef MIRAGE_ROBOT_BRIDGE_REALTIME_SIM_FLAGS_H_
#define MIRAGE_ROBOT_BRIDGE_REALTIME_SIM_FLAGS_H_

#include <CLI/CLI.hpp>

#include "proto/convert/sim_model_flags.h"
#include "robot_bridge/realtime_sim_loop.h"

namespace mirage::robot_bridge {

// The simulation's flags, the same on every simulated robot behind topics (mirage-ros-sim,
// mirage-ros2-sim, the tests' Fast DDS peer).
inline void AddRealtimeSimFlags(CLI::App* app, RealtimeSimOptions* o) {
  app->add_option("--world", o->world,
                  "BARN world number (of data/barn, or $MIRAGE_BARN_DIR) or world file")
      ->capture_default_str();
  app->add_option("--walls", o->walls, "containment walls file (default: beside the worlds)");
  app->add_option("--rate", o->rate_hz, "physics steps and sensor messages per second")
      ->check(CLI::Range(1.0, 200.0))
      ->capture_default_str();
  app->add_option("--cmd-timeout", o->cmd_timeout_s,
                  "seconds a cmd_vel is held before the base stops on its own")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--seed", o->seed, "LiDAR noise seed")->capture_default_str();
  app->add_option("--trajectory", o->trajectory_out, "write the run's trajectory CSV here");
  proto_convert::AddSimModelOptions(app, &o->sim_model);
}

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_REALTIME_SIM_FLAGS_H_
