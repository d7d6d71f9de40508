#include "core/sim/physics_model.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include "core/sim/physics_robot.h"

namespace mirage::sim {
namespace {

class PhysicsModel final : public RobotModel {
 public:
  explicit PhysicsModel(std::unique_ptr<PhysicsRobot> robot) : robot_(std::move(robot)) {}

  void Step(const robot::Twist& command, double dt) override { robot_->Step(command, dt); }
  geometry::Pose2 TruePose() const override { return robot_->pose(); }
  geometry::Pose2 OdometryPose() const override { return robot_->odometry_pose(); }
  robot::Twist OdometryVelocity() const override { return robot_->odometry_velocity(); }
  bool Collided() const override { return !robot_->contact().part.empty(); }

 private:
  std::unique_ptr<PhysicsRobot> robot_;
};

}  // namespace

RobotModelFactory PhysicsModelFactory(const JackalConfig& config) {
  return [config](const std::vector<geometry::Circle>& obstacles, const geometry::Pose2& start,
                  uint64_t seed) -> std::unique_ptr<RobotModel> {
    absl::StatusOr<std::unique_ptr<PhysicsRobot>> robot =
        PhysicsRobot::Create(config, obstacles, start, seed);
    if (!robot.ok()) {
      std::fprintf(stderr, "the physics simulator could not be built: %s\n",
                   std::string(robot.status().message()).c_str());
      std::abort();
    }
    return std::make_unique<PhysicsModel>(*std::move(robot));
  };
}

}  // namespace mirage::sim
