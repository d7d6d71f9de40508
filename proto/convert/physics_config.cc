#include "proto/convert/physics_config.h"

#include "core/common/atomic_file.h"
#include "proto/convert/config_text.h"

namespace mirage::proto_convert {
namespace {

namespace pb = ::mirage::config::v1;

void ApplyPhysics(const pb::PhysicsConfig& m, sim::JackalConfig* c) {
  const pb::ChassisConfig& chassis = m.chassis();
  MIRAGE_APPLY(chassis, length, c->chassis_length);
  MIRAGE_APPLY(chassis, width, c->chassis_width);
  MIRAGE_APPLY(chassis, height, c->chassis_height);
  MIRAGE_APPLY(chassis, clearance, c->chassis_clearance);
  MIRAGE_APPLY(chassis, mass, c->chassis_mass);
  MIRAGE_APPLY(chassis, ixx, c->chassis_ixx);
  MIRAGE_APPLY(chassis, iyy, c->chassis_iyy);
  MIRAGE_APPLY(chassis, izz, c->chassis_izz);
  const pb::WheelsConfig& wheels = m.wheels();
  MIRAGE_APPLY(wheels, radius, c->wheel_radius);
  MIRAGE_APPLY(wheels, width, c->wheel_width);
  MIRAGE_APPLY(wheels, x, c->wheel_x);
  MIRAGE_APPLY(wheels, y, c->wheel_y);
  MIRAGE_APPLY(wheels, mass, c->wheel_mass);
  const pb::FendersConfig& fenders = m.fenders();
  MIRAGE_APPLY(fenders, enabled, c->fenders);
  MIRAGE_APPLY(fenders, length, c->fender_length);
  MIRAGE_APPLY(fenders, width, c->fender_width);
  const pb::DriveConfig& drive = m.drive();
  MIRAGE_APPLY(drive, wheel_separation, c->wheel_separation);
  MIRAGE_APPLY(drive, wheel_separation_multiplier, c->wheel_separation_multiplier);
  MIRAGE_APPLY(drive, wheel_torque_limit, c->wheel_torque_limit);
  MIRAGE_APPLY(drive, wheel_velocity_gain, c->wheel_velocity_gain);
  MIRAGE_APPLY(drive, wheel_armature, c->wheel_armature);
  MIRAGE_APPLY(drive, ground_friction, c->ground_friction);
  ApplyLimits(drive.limits(), &c->limits);
  MIRAGE_APPLY(m.odometry(), gyro_noise_std, c->gyro_noise_std);
  MIRAGE_APPLY(m.odometry(), gyro_bias, c->gyro_bias);
  MIRAGE_APPLY(m, timestep, c->timestep);
  MIRAGE_APPLY(m, obstacle_height, c->obstacle_height);
}

}  // namespace

absl::StatusOr<sim::JackalConfig> ApplyPhysicsConfig(const pb::PhysicsConfig& config,
                                                     absl::string_view name,
                                                     const sim::JackalConfig& defaults) {
  sim::JackalConfig c = defaults;
  ApplyPhysics(config, &c);
  if (absl::Status s = c.Validate(); !s.ok()) return ConfigError(name, s.message());
  return c;
}

absl::StatusOr<sim::JackalConfig> ParsePhysicsConfig(absl::string_view text, absl::string_view name,
                                                     const sim::JackalConfig& defaults) {
  pb::PhysicsConfig config;
  if (absl::Status s = ParseConfigText(text, name, &config); !s.ok()) return s;
  return ApplyPhysicsConfig(config, name, defaults);
}

absl::StatusOr<sim::JackalConfig> LoadPhysicsConfig(const std::string& path,
                                                    const sim::JackalConfig& defaults) {
  if (path.empty()) return ParsePhysicsConfig("", "built-in defaults", defaults);
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return text.status();
  return ParsePhysicsConfig(*text, path, defaults);
}

}  // namespace mirage::proto_convert
