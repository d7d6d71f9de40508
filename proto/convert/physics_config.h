#ifndef MIRAGE_PROTO_CONVERT_PHYSICS_CONFIG_H_
#define MIRAGE_PROTO_CONVERT_PHYSICS_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/sim/jackal_model.h"
#include "mirage/config/v1/physics.pb.h"

namespace mirage::proto_convert {

// Parses text-proto (mirage.config.v1.PhysicsConfig) over 'defaults': present fields replace
// defaults, absent ones keep them. Unknown fields and syntax errors are InvalidArgument with
// 'name', line and column; the result is validated (JackalConfig::Validate, InvalidArgument
// with 'name' and the field).
absl::StatusOr<sim::JackalConfig> ParsePhysicsConfig(absl::string_view text, absl::string_view name,
                                                     const sim::JackalConfig& defaults);

// The same for a parsed message (e.g. a section of another config); errors name 'name'.
absl::StatusOr<sim::JackalConfig> ApplyPhysicsConfig(const config::v1::PhysicsConfig& config,
                                                     absl::string_view name,
                                                     const sim::JackalConfig& defaults);

// Reads and parses a physics config file; an empty path gives the validated defaults.
absl::StatusOr<sim::JackalConfig> LoadPhysicsConfig(const std::string& path,
                                                    const sim::JackalConfig& defaults);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_PHYSICS_CONFIG_H_
