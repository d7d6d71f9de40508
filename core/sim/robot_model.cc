#include "core/sim/robot_model.h"

#include "core/sim/robot_outline.h"

namespace mirage::sim {
namespace {

class KinematicModel final : public RobotModel {
 public:
  KinematicModel(const robot::Limits& limits, const RobotOutline& outline,
                 const std::vector<geometry::Circle>& obstacles, const geometry::Pose2& start)
      : unicycle_(limits, start), outline_(outline), obstacles_(obstacles) {}

  void Step(const robot::Twist& command, double dt) override {
    unicycle_.Step(command, dt);
    collided_ = collided_ || Collides(outline_, unicycle_.pose(), obstacles_);
  }
  geometry::Pose2 TruePose() const override { return unicycle_.pose(); }
  geometry::Pose2 OdometryPose() const override { return unicycle_.pose(); }
  robot::Twist OdometryVelocity() const override { return unicycle_.velocity(); }
  bool Collided() const override { return collided_; }

 private:
  robot::Unicycle unicycle_;
  RobotOutline outline_;
  std::vector<geometry::Circle> obstacles_;
  bool collided_ = false;
};

}  // namespace

std::unique_ptr<RobotModel> MakeKinematicModel(const robot::Limits& limits,
                                               const RobotOutline& outline,
                                               const std::vector<geometry::Circle>& obstacles,
                                               const geometry::Pose2& start) {
  return std::make_unique<KinematicModel>(limits, outline, obstacles, start);
}

}  // namespace mirage::sim
