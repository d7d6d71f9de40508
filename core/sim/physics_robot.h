#ifndef MIRAGE_CORE_SIM_PHYSICS_ROBOT_H_
#define MIRAGE_CORE_SIM_PHYSICS_ROBOT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/rng.h"
#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"
#include "core/robot/unicycle.h"
#include "core/sim/jackal_model.h"

namespace mirage::sim {

// What touched what: the robot's part ("chassis", "wheel_fl", ..., "fenders") and the index of
// the obstacle (in the list the robot was built with).
struct PhysicsContact {
  std::string part;
  int obstacle = -1;
  double t = 0.0;        // seconds since the start
  geometry::Pose2 pose;  // the robot's true pose then
};

// A Jackal in MuJoCo (JackalMjcf) among static cylinders: a skid-steer drive that slips, wheel
// torque limits, ground friction. Each Step follows a velocity command for a while, as the
// Jackal's diff-drive controller would (within robot::Limits, then wheel speeds through the
// controller's wheel-separation multiplier), at the physics time step. It reports the true
// pose (for scoring and the trajectory file), the odometry a robot would report (wheel
// encoders for v, a gyro for w: it drifts with slip) and the first contact between any robot
// geom and an obstacle (the BARN harness's rule). Not thread-safe; one instance per run.
class PhysicsRobot {
 public:
  // InvalidArgument for an invalid 'config' or start pose; Internal when MuJoCo refuses the
  // model (its message). 'seed' draws the gyro's noise.
  static absl::StatusOr<std::unique_ptr<PhysicsRobot>> Create(
      const JackalConfig& config, const std::vector<geometry::Circle>& obstacles,
      const geometry::Pose2& start, uint64_t seed);
  ~PhysicsRobot();
  PhysicsRobot(const PhysicsRobot&) = delete;
  PhysicsRobot& operator=(const PhysicsRobot&) = delete;

  // Follows 'command' for 'dt' seconds: the whole physics steps that bring t() to the sum of
  // the dt so far (to within half a step). The first contact with an obstacle is kept
  // (contact()); stepping goes on.
  void Step(const robot::Twist& command, double dt);

  double t() const;               // simulated seconds since the start
  geometry::Pose2 pose() const;   // ground truth, plan view (the chassis centre)
  robot::Twist velocity() const;  // ground truth: forward speed and yaw rate
  const geometry::Pose2& odometry_pose() const { return odom_pose_; }  // starts at 'start'
  const robot::Twist& odometry_velocity() const { return odom_velocity_; }
  // What the wheel encoders alone say: v from the wheels' mean speed, w from the sides'
  // difference over the true wheel separation (a skid-steer's slip makes it overstate turns).
  robot::Twist encoder_velocity() const;
  // The command the drive is following now (after the limits).
  const robot::Twist& drive_command() const { return drive_; }
  // The first contact with an obstacle since the start; part empty when none.
  const PhysicsContact& contact() const { return contact_; }
  // Robot-obstacle contacts now (after the last physics step).
  std::vector<PhysicsContact> Contacts() const;
  const JackalConfig& config() const { return config_; }

 private:
  struct MuJoCo;  // the model and data, kept out of this header
  PhysicsRobot(const JackalConfig& config, std::unique_ptr<MuJoCo> mj, uint64_t seed);
  void SetWheelSpeeds();
  void IntegrateOdometry(double gyro_noise);

  JackalConfig config_;
  std::unique_ptr<MuJoCo> mj_;
  common::Rng rng_;
  robot::Twist drive_;
  geometry::Pose2 odom_pose_;
  robot::Twist odom_velocity_;
  PhysicsContact contact_;
  double target_t_ = 0.0;  // the sum of the Step durations
  int64_t steps_ = 0;      // physics steps taken
};

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_PHYSICS_ROBOT_H_
