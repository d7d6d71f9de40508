#include "proto/convert/physics_config.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/proto/config_fields.h"

namespace mirage::proto_convert {
namespace {

using sim::JackalConfig;
using testing::ExpectInvalid;
using testing::SourcePath;

// Every field of JackalConfig: a field added there must be added here, to physics.proto, to
// physics_config.cc and to config/physics.textproto (the size check is the reminder).
#define MIRAGE_FIELD(f) v(#f, x.f, y.f)
template <typename S, typename V>
void VisitJackal(S& x, S& y, V& v) {
  MIRAGE_FIELD(chassis_length);
  MIRAGE_FIELD(chassis_width);
  MIRAGE_FIELD(chassis_height);
  MIRAGE_FIELD(chassis_clearance);
  MIRAGE_FIELD(chassis_mass);
  MIRAGE_FIELD(chassis_ixx);
  MIRAGE_FIELD(chassis_iyy);
  MIRAGE_FIELD(chassis_izz);
  MIRAGE_FIELD(wheel_radius);
  MIRAGE_FIELD(wheel_width);
  MIRAGE_FIELD(wheel_x);
  MIRAGE_FIELD(wheel_y);
  MIRAGE_FIELD(wheel_mass);
  MIRAGE_FIELD(fenders);
  MIRAGE_FIELD(fender_length);
  MIRAGE_FIELD(fender_width);
  MIRAGE_FIELD(wheel_separation);
  MIRAGE_FIELD(wheel_separation_multiplier);
  MIRAGE_FIELD(wheel_torque_limit);
  MIRAGE_FIELD(wheel_velocity_gain);
  MIRAGE_FIELD(wheel_armature);
  MIRAGE_FIELD(ground_friction);
  MIRAGE_FIELD(limits.v_min);
  MIRAGE_FIELD(limits.v_max);
  MIRAGE_FIELD(limits.w_max);
  MIRAGE_FIELD(limits.linear_accel);
  MIRAGE_FIELD(limits.angular_accel);
  MIRAGE_FIELD(timestep);
  MIRAGE_FIELD(gyro_noise_std);
  MIRAGE_FIELD(gyro_bias);
  MIRAGE_FIELD(obstacle_height);
}
#undef MIRAGE_FIELD
static_assert(sizeof(JackalConfig) == 248, "JackalConfig changed: update the physics schema");

void ExpectEqual(const JackalConfig& a, const JackalConfig& b) {
  testing::Compare compare;
  VisitJackal(a, b, compare);
  EXPECT_EQ(compare.fields, 31);
}

JackalConfig Perturbed() {
  return testing::PerturbedDefaults<JackalConfig>(
      [](auto& x, auto& y, auto& v) { VisitJackal(x, y, v); });
}

TEST(PhysicsConfigTest, TheShippedFileEqualsTheDefaults) {
  absl::StatusOr<JackalConfig> c =
      LoadPhysicsConfig(SourcePath("config/physics.textproto"), JackalConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, JackalConfig{});
}

TEST(PhysicsConfigTest, TheShippedFileListsEveryField) {
  absl::StatusOr<JackalConfig> c =
      LoadPhysicsConfig(SourcePath("config/physics.textproto"), Perturbed());
  ASSERT_TRUE(c.ok()) << c.status();
  ExpectEqual(*c, JackalConfig{});
}

TEST(PhysicsConfigTest, APartialFileChangesOnlyItsFields) {
  absl::StatusOr<JackalConfig> c = ParsePhysicsConfig(
      "wheels { radius: 0.1 }\nfenders { enabled: true }\ndrive { limits { v_max: 1.5 } }\n"
      "odometry { gyro_bias: 0.01 }\ntimestep: 0.001\n",
      "partial", JackalConfig{});
  ASSERT_TRUE(c.ok()) << c.status();
  JackalConfig want;
  want.wheel_radius = 0.1;
  want.fenders = true;
  want.limits.v_max = 1.5;
  want.gyro_bias = 0.01;
  want.timestep = 0.001;
  ExpectEqual(*c, want);
}

TEST(PhysicsConfigTest, InvalidValuesAreRejectedNamingTheFileAndField) {
  auto parse = [](const char* text) {
    return ParsePhysicsConfig(text, "physics.textproto", JackalConfig{}).status();
  };
  ExpectInvalid(parse("chassis { mass: 0 }"), "physics.textproto", "chassis_mass");
  ExpectInvalid(parse("wheels { radius: -0.1 }"), "physics.textproto", "wheel_radius");
  ExpectInvalid(parse("wheels { radius: nan }"), "physics.textproto", "wheel_radius");
  ExpectInvalid(parse("drive { wheel_torque_limit: inf }"), "physics.textproto",
                "wheel_torque_limit");
  ExpectInvalid(parse("drive { limits { v_max: -1 } }"), "physics.textproto", "v_max");
  ExpectInvalid(parse("timestep: 0.05"), "physics.textproto", "timestep");
  ExpectInvalid(parse("odometry { gyro_noise_std: -1 }"), "physics.textproto", "gyro_noise_std");
  ExpectInvalid(parse("wheel { radius: 0.1 }"), "physics.textproto", "wheel");
}

}  // namespace
}  // namespace mirage::proto_convert
