#ifndef MIRAGE_CORE_SIM_JACKAL_MODEL_H_
#define MIRAGE_CORE_SIM_JACKAL_MODEL_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/geometry/shapes.h"
#include "core/robot/unicycle.h"

namespace mirage::sim {

// The Clearpath Jackal as the physics simulator builds it (its published dimensions and the
// collision geometry of its Gazebo model: the chassis box and four wheels; the fenders' outline
// as an option), its skid-steer drive (the diff-drive controller's wheel-separation
// multiplier, velocity actuators with a torque limit) and the integration settings. Lengths in
// metres, masses in kg, the base frame at the chassis centre on the ground (x forward, y left,
// z up).
struct JackalConfig {
  // Chassis: a box of these sizes, its bottom chassis_clearance above the ground.
  double chassis_length = 0.42;
  double chassis_width = 0.31;
  double chassis_height = 0.184;
  double chassis_clearance = 0.0635;  // wheel radius less the axle's 0.0345 m above the chassis
  double chassis_mass = 16.523;
  // The chassis's principal moments of inertia (kg m^2), as the Jackal's URDF gives them.
  double chassis_ixx = 0.3136;
  double chassis_iyy = 0.3922;
  double chassis_izz = 0.4485;
  // Wheels: cylinders on axles along y at (+-wheel_x, +-wheel_y), wheel_radius above ground.
  double wheel_radius = 0.098;
  double wheel_width = 0.04;
  double wheel_x = 0.131;
  double wheel_y = 0.187795;
  double wheel_mass = 0.477;
  // The fenders' plan outline (0.508 x 0.430 m) as collision geometry too (thin boxes at the
  // chassis top), as the "fenders" outline option of the kinematic model.
  bool fenders = false;
  double fender_length = 0.508;
  double fender_width = 0.430;

  // Drive: (v, w) -> wheel speeds as jackal_control's diff_drive_controller computes them,
  // with the track it believes in: wheel_separation * multiplier (skid-steer slips sideways,
  // so it turns less than a differential drive of the true track would).
  double wheel_separation = 0.37559;
  double wheel_separation_multiplier = 1.5;
  double wheel_torque_limit = 10.0;   // N m per wheel
  double wheel_velocity_gain = 20.0;  // N m per rad/s of wheel speed error (the actuator's kv)
  // The motor's rotor inertia seen at the wheel through the gearbox (kg m^2, MuJoCo's joint
  // armature). It steadies the wheels against the ground's scrub when turning: without it the
  // light wheels chatter between sticking and slipping and a turn in place makes a third of
  // the commanded rate; with it about 0.8 (a skid-steer's slip), as the 1.5 multiplier expects.
  double wheel_armature = 0.05;
  double ground_friction = 1.0;  // sliding friction, wheels and ground
  robot::Limits limits;          // the command's velocity and acceleration limits

  // Integration: the implicit integrator, stable at any step; explicit Euler's velocity
  // servos are stable only while timestep < 2 I / kv (0.23 ms for a bare wheel: docs/physics.md).
  double timestep = 0.002;  // seconds

  // Odometry: wheel encoders for v, a gyro for w (robot_localization's use on the Jackal),
  // with the gyro's white noise (rad/s, per control step) and a constant bias (rad/s).
  double gyro_noise_std = 0.0;
  double gyro_bias = 0.0;

  // Obstacles: vertical cylinders this tall.
  double obstacle_height = 1.0;

  // InvalidArgument naming the field unless sizes, masses, inertias, gains, limits and the
  // step are finite and positive (clearance, armature and noise >= 0, bias finite), the
  // wheels reach below the chassis, and the step is at most 10 ms.
  absl::Status Validate() const;
};

// The MJCF (MuJoCo's XML) of a Jackal at the origin in a world of 'obstacles' (vertical
// cylinders, the BARN world's and its containment walls) on a ground plane. Names the model's
// parts for PhysicsRobot: body "chassis", joints "wheel_fl/fr/rl/rr", geoms "chassis",
// "wheel_*", "fender*" (robot) and "obstacle_<i>" (the i-th obstacle), actuators
// "drive_<wheel>". 'config' must be valid.
std::string JackalMjcf(const JackalConfig& config, const std::vector<geometry::Circle>& obstacles);

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_JACKAL_MODEL_H_
