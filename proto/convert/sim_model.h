#ifndef MIRAGE_PROTO_CONVERT_SIM_MODEL_H_
#define MIRAGE_PROTO_CONVERT_SIM_MODEL_H_

#include <string>

#include "absl/status/status.h"
#include "core/sim/episode.h"

namespace mirage::proto_convert {

// Which simulated robot a run drives, as `mirage eval`, `mirage-bridge --robot sim` and
// `mirage-ros-sim` choose it (--sim, --outline, --physics-config).
struct SimModelOptions {
  std::string sim = "kinematic";   // "kinematic" (the unicycle) or "physics" (MuJoCo's Jackal)
  std::string outline = "jackal";  // the collision outline: "jackal", "chassis" or "fenders"
  std::string physics_config;      // config/physics.textproto's format; empty: built-in
};

// The choice as the text a summary or a log records, e.g. "physics (jackal outline)".
std::string DescribeSimModel(const SimModelOptions& options);

// Sets 'episode's robot model and collision outline from 'options': the kinematic model checks
// JackalOutline(outline) with the physics config's dimensions; the physics model collides
// the chassis and wheels, and the fenders too when the outline is "fenders" or the config
// enables them. InvalidArgument for an unknown sim or outline, a bad physics config (the
// file and the field named), or "chassis" with the physics model (its bodies are the whole
// robot); FailedPrecondition for "physics" in a build without MuJoCo (MIRAGE_WITH_PHYSICS=OFF).
// 'episode' is unchanged on error.
absl::Status ApplySimModel(const SimModelOptions& options, sim::EpisodeConfig* episode);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_SIM_MODEL_H_
