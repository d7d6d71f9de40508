#include "core/sim/jackal_model.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace mirage::sim {
namespace {

absl::Status Bad(const char* field, const char* rule, double value) {
  return absl::InvalidArgumentError(
      absl::StrCat("JackalConfig.", field, " must be ", rule, ", got ", value));
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }

// The four wheels: name, x sign, y sign.
struct Wheel {
  const char* name;
  int sx, sy;
};
constexpr Wheel kWheels[4] = {{"fl", 1, 1}, {"fr", 1, -1}, {"rl", -1, 1}, {"rr", -1, -1}};

}  // namespace

absl::Status JackalConfig::Validate() const {
  struct Field {
    const char* name;
    double value;
  };
  for (const Field& f : {Field{"chassis_length", chassis_length},
                         {"chassis_width", chassis_width},
                         {"chassis_height", chassis_height},
                         {"chassis_mass", chassis_mass},
                         {"chassis_ixx", chassis_ixx},
                         {"chassis_iyy", chassis_iyy},
                         {"chassis_izz", chassis_izz},
                         {"wheel_radius", wheel_radius},
                         {"wheel_width", wheel_width},
                         {"wheel_x", wheel_x},
                         {"wheel_y", wheel_y},
                         {"wheel_mass", wheel_mass},
                         {"fender_length", fender_length},
                         {"fender_width", fender_width},
                         {"wheel_separation", wheel_separation},
                         {"wheel_separation_multiplier", wheel_separation_multiplier},
                         {"wheel_torque_limit", wheel_torque_limit},
                         {"wheel_velocity_gain", wheel_velocity_gain},
                         {"ground_friction", ground_friction},
                         {"timestep", timestep},
                         {"obstacle_height", obstacle_height}}) {
    if (!Positive(f.value)) return Bad(f.name, "positive and finite", f.value);
  }
  if (!(std::isfinite(wheel_armature) && wheel_armature >= 0.0)) {
    return Bad("wheel_armature", "finite and >= 0", wheel_armature);
  }
  if (!(std::isfinite(chassis_clearance) && chassis_clearance >= 0.0)) {
    return Bad("chassis_clearance", "finite and >= 0", chassis_clearance);
  }
  if (!(chassis_clearance < 2.0 * wheel_radius)) {
    return Bad("chassis_clearance", "below the wheels' top (2 x wheel_radius)", chassis_clearance);
  }
  if (timestep > 0.01) return Bad("timestep", "at most 0.01 s", timestep);
  if (!(std::isfinite(gyro_noise_std) && gyro_noise_std >= 0.0)) {
    return Bad("gyro_noise_std", "finite and >= 0", gyro_noise_std);
  }
  if (!std::isfinite(gyro_bias)) return Bad("gyro_bias", "finite", gyro_bias);
  if (wheel_y - 0.5 * wheel_width < 0.5 * chassis_width) {
    return Bad("wheel_y", "outside the chassis (wheel_y - wheel_width / 2 >= chassis_width / 2)",
               wheel_y);
  }
  return limits.Validate();
}

std::string JackalMjcf(const JackalConfig& c, const std::vector<geometry::Circle>& obstacles) {
  const double chassis_z = c.chassis_clearance + 0.5 * c.chassis_height;
  const double r = c.wheel_radius, half_w = 0.5 * c.wheel_width;
  // A solid cylinder's moments: about its axis (y here) and across it.
  const double wheel_axial = 0.5 * c.wheel_mass * r * r;
  const double wheel_across = c.wheel_mass * (3.0 * r * r + c.wheel_width * c.wheel_width) / 12.0;
  std::string x = absl::StrFormat(
      "<mujoco model=\"jackal\">\n"
      "  <compiler angle=\"radian\"/>\n"
      "  <option timestep=\"%.9g\" integrator=\"implicit\" cone=\"elliptic\" gravity=\"0 0 "
      "-9.81\"/>\n"
      "  <size nconmax=\"400\" njmax=\"1200\"/>\n"
      "  <default><geom condim=\"3\" friction=\"%.9g 0.005 0.0001\"/></default>\n"
      "  <worldbody>\n"
      "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"1\" "
      "conaffinity=\"1\"/>\n",
      c.timestep, c.ground_friction);
  const double h = 0.5 * c.obstacle_height;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const geometry::Circle& o = obstacles[i];
    absl::StrAppendFormat(&x,
                          "    <geom name=\"obstacle_%d\" type=\"cylinder\" group=\"2\" "
                          "contype=\"2\" conaffinity=\"2\" "
                          "size=\"%.9g %.9g\" pos=\"%.9g %.9g %.9g\"/>\n",
                          i, o.radius, h, o.centre.x, o.centre.y, h);
  }
  absl::StrAppendFormat(&x,
                        "    <body name=\"chassis\" pos=\"0 0 %.9g\">\n"
                        "      <freejoint name=\"base\"/>\n"
                        "      <inertial pos=\"0 0 0\" mass=\"%.9g\" "
                        "diaginertia=\"%.9g %.9g %.9g\"/>\n"
                        "      <geom name=\"chassis\" type=\"box\" size=\"%.9g %.9g %.9g\" "
                        "contype=\"2\" conaffinity=\"2\"/>\n",
                        chassis_z, c.chassis_mass, c.chassis_ixx, c.chassis_iyy, c.chassis_izz,
                        0.5 * c.chassis_length, 0.5 * c.chassis_width, 0.5 * c.chassis_height);
  if (c.fenders) {
    // A thin plate of the fenders' outline at the wheels' top: in plan view, what the fenders
    // add to the chassis and wheels.
    absl::StrAppendFormat(&x,
                          "      <geom name=\"fenders\" type=\"box\" size=\"%.9g %.9g 0.01\" "
                          "contype=\"2\" conaffinity=\"2\" "
                          "pos=\"0 0 %.9g\"/>\n",
                          0.5 * c.fender_length, 0.5 * c.fender_width, 2.0 * r - chassis_z);
  }
  for (const Wheel& w : kWheels) {
    absl::StrAppendFormat(
        &x,
        "      <body name=\"wheel_%s\" pos=\"%.9g %.9g %.9g\">\n"
        "        <joint name=\"wheel_%s\" type=\"hinge\" axis=\"0 1 0\" armature=\"%.9g\"/>\n"
        "        <inertial pos=\"0 0 0\" mass=\"%.9g\" diaginertia=\"%.9g %.9g %.9g\"/>\n"
        "        <geom name=\"wheel_%s\" type=\"cylinder\" size=\"%.9g %.9g\" "
        "quat=\"0.70710678118654757 0.70710678118654757 0 0\" contype=\"2\" "
        "conaffinity=\"2\"/>\n"
        "        <geom name=\"tyre_%s\" type=\"sphere\" size=\"%.9g\" contype=\"1\" "
        "conaffinity=\"1\"/>\n"
        "      </body>\n",
        w.name, w.sx * c.wheel_x, w.sy * c.wheel_y, r - chassis_z, w.name, c.wheel_armature,
        c.wheel_mass, wheel_across, wheel_axial, wheel_across, w.name, r, half_w, w.name, r);
  }
  x += "    </body>\n  </worldbody>\n  <actuator>\n";
  for (const Wheel& w : kWheels) {
    absl::StrAppendFormat(&x,
                          "    <velocity name=\"drive_%s\" joint=\"wheel_%s\" kv=\"%.9g\" "
                          "forcelimited=\"true\" forcerange=\"%.9g %.9g\"/>\n",
                          w.name, w.name, c.wheel_velocity_gain, -c.wheel_torque_limit,
                          c.wheel_torque_limit);
  }
  x += "  </actuator>\n</mujoco>\n";
  return x;
}

}  // namespace mirage::sim
