#ifndef MIRAGE_PROTO_CONVERT_SIM_MODEL_FLAGS_H_
#define MIRAGE_PROTO_CONVERT_SIM_MODEL_FLAGS_H_

#include <CLI/CLI.hpp>

#include "proto/convert/sim_model.h"

namespace mirage::proto_convert {

// The simulated robot's flags, the same on every binary that runs one: --sim, --outline and
// --physics-config (checked by ApplySimModel).
inline void AddSimModelOptions(CLI::App* app, SimModelOptions* options) {
  app->add_option("--sim", options->sim,
                  "The robot model: kinematic (a unicycle that follows every command) or physics "
                  "(the MuJoCo Jackal: skid-steer slip, torque limits, drifting odometry, "
                  "MuJoCo's contacts)")
      ->check(CLI::IsMember({"kinematic", "physics"}))
      ->capture_default_str();
  app->add_option("--outline", options->outline,
                  "The collision outline: jackal (chassis and wheels, as BARN's Gazebo counts "
                  "contacts), chassis (the chassis box alone, kinematic only, for comparison) or "
                  "fenders (the 0.508 x 0.430 m fenders too)")
      ->check(CLI::IsMember({"jackal", "chassis", "fenders"}))
      ->capture_default_str();
  app->add_option("--physics-config", options->physics_config,
                  "The Jackal's physics parameters (text-proto, see config/physics.textproto; "
                  "default: built-in); its dimensions also size the kinematic outline")
      ->check(CLI::ExistingFile);
}

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_SIM_MODEL_FLAGS_H_
