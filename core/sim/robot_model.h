#ifndef MIRAGE_CORE_SIM_ROBOT_MODEL_H_
#define MIRAGE_CORE_SIM_ROBOT_MODEL_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"
#include "core/robot/unicycle.h"
#include "core/sim/robot_outline.h"

namespace mirage::sim {

// The robot a simulated run drives (sim::Episode): what it does with a command, where it
// truly is, what it reports, and whether it touched an obstacle. Two models stand behind it:
// the kinematic unicycle (MakeKinematicModel: it follows every command within its limits, its
// odometry is the truth, its outline is checked against the cylinders) and the MuJoCo Jackal
// (sim/physics_model.h: it slips, its odometry drifts, MuJoCo reports its contacts).
class RobotModel {
 public:
  virtual ~RobotModel() = default;
  // Follows 'command' for 'dt' seconds.
  virtual void Step(const robot::Twist& command, double dt) = 0;
  // Where the robot is: scoring, the trajectory file and the LiDAR's place.
  virtual geometry::Pose2 TruePose() const = 0;
  // What the robot reports of itself (its odometry frame is the world frame at the start).
  virtual geometry::Pose2 OdometryPose() const = 0;
  virtual robot::Twist OdometryVelocity() const = 0;
  // Whether it has touched an obstacle since the start (checked after each Step by the
  // kinematic model, at every physics step by MuJoCo).
  virtual bool Collided() const = 0;
};

// Makes a run's robot: the world's obstacles, the start pose and the run's seed (for any noise
// the model draws).
using RobotModelFactory = std::function<std::unique_ptr<RobotModel>(
    const std::vector<geometry::Circle>& obstacles, const geometry::Pose2& start, uint64_t seed)>;

// The kinematic unicycle within 'limits'; a collision is any part of 'outline' at the pose
// touching any of 'obstacles' (sim::Collides) after a Step.
std::unique_ptr<RobotModel> MakeKinematicModel(const robot::Limits& limits,
                                               const RobotOutline& outline,
                                               const std::vector<geometry::Circle>& obstacles,
                                               const geometry::Pose2& start);

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_ROBOT_MODEL_H_
