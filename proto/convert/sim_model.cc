#include "proto/convert/sim_model.h"

#include "absl/strings/str_cat.h"
#include "core/common/quote.h"
#include "core/sim/robot_outline.h"
#include "proto/convert/physics_config.h"
#ifdef MIRAGE_WITH_PHYSICS
#include "core/sim/physics_model.h"
#endif

namespace mirage::proto_convert {

std::string DescribeSimModel(const SimModelOptions& options) {
  return absl::StrCat(options.sim, " (", options.outline, " outline",
                      options.physics_config.empty() ? "" : ", ", options.physics_config, ")");
}

absl::Status ApplySimModel(const SimModelOptions& options, sim::EpisodeConfig* episode) {
  if (options.sim != "kinematic" && options.sim != "physics") {
    return absl::InvalidArgumentError(absl::StrCat(
        "unknown simulator ", common::QuoteForMessage(options.sim), ": kinematic or physics"));
  }
  absl::StatusOr<sim::OutlineKind> kind = sim::ParseOutlineKind(options.outline);
  if (!kind.ok()) return kind.status();
  absl::StatusOr<sim::JackalConfig> jackal =
      LoadPhysicsConfig(options.physics_config, sim::JackalConfig{});
  if (!jackal.ok()) return jackal.status();
  if (*kind == sim::OutlineKind::kFenders) jackal->fenders = true;
  if (jackal->fenders) kind = sim::OutlineKind::kFenders;
  if (options.sim == "kinematic") {
    episode->robot_model = nullptr;
    episode->collision_outline = sim::JackalOutline(*kind, *jackal);
    return absl::OkStatus();
  }
  if (*kind == sim::OutlineKind::kChassis) {
    return absl::InvalidArgumentError(
        "the chassis-only outline is the kinematic model's comparison: the physics model "
        "collides every body of the robot (chassis and wheels; fenders as an option)");
  }
#ifdef MIRAGE_WITH_PHYSICS
  episode->robot_model = sim::PhysicsModelFactory(*jackal);
  episode->collision_outline = sim::JackalOutline(*kind, *jackal);  // pictures and replays
  return absl::OkStatus();
#else
  return absl::FailedPreconditionError(
      "--sim physics: this build has no physics simulator (MIRAGE_WITH_PHYSICS=OFF)");
#endif
}

}  // namespace mirage::proto_convert
