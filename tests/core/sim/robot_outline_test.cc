#include "core/sim/robot_outline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/rng.h"

namespace mirage::sim {
namespace {

TEST(RobotOutlineTest, TheJackalIsItsChassisAndFourWheels) {
  const RobotOutline jackal = JackalOutline(OutlineKind::kJackal);
  ASSERT_TRUE(jackal.Validate().ok());
  ASSERT_EQ(jackal.parts.size(), 5u);
  EXPECT_EQ(jackal.parts[0].name, "chassis");
  EXPECT_DOUBLE_EQ(jackal.parts[0].length, 0.42);
  EXPECT_DOUBLE_EQ(jackal.parts[0].width, 0.31);
  // The wheels' plan rectangles: 2 r x width at (+-0.131, +-0.187795); the whole plan outline
  // is 0.458 x 0.4156 m.
  double max_x = 0.0, max_y = 0.0;
  for (const OutlinePart& p : jackal.parts) {
    max_x = std::max(max_x, std::abs(p.centre_x) + 0.5 * p.length);
    max_y = std::max(max_y, std::abs(p.centre_y) + 0.5 * p.width);
  }
  EXPECT_NEAR(2.0 * max_x, 0.458, 1e-9);
  EXPECT_NEAR(2.0 * max_y, 0.41559, 1e-9);
  EXPECT_NEAR(jackal.BoundingRadius(), std::hypot(0.229, 0.207795), 1e-9);

  EXPECT_EQ(JackalOutline(OutlineKind::kChassis).parts.size(), 1u);
  const RobotOutline fenders = JackalOutline(OutlineKind::kFenders);
  ASSERT_EQ(fenders.parts.size(), 6u);
  EXPECT_EQ(fenders.parts.back().name, "fenders");
  EXPECT_NEAR(fenders.BoundingRadius(), std::hypot(0.254, 0.215), 1e-9);
}

TEST(RobotOutlineTest, NamesRoundTripAndUnknownOnesAreErrors) {
  for (OutlineKind k : {OutlineKind::kJackal, OutlineKind::kChassis, OutlineKind::kFenders}) {
    absl::StatusOr<OutlineKind> parsed = ParseOutlineKind(OutlineKindName(k));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, k);
  }
  absl::StatusOr<OutlineKind> bad = ParseOutlineKind(std::string(10000, 'x'));
  ASSERT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_LT(bad.status().message().size(), 200u) << "the name is not echoed whole";
}

// A post beside the robot that only the front-left wheel reaches: a wheel graze is a
// collision, which the chassis-only box misses.
TEST(RobotOutlineTest, AWheelGrazeIsACollisionTheChassisBoxMisses) {
  // Wheel fl spans x in [0.033, 0.229], y in [0.167795, 0.207795].
  const std::vector<geometry::Circle> post = {{{0.131, 0.207795 + 0.05}, 0.05}};
  const RobotOutline jackal = JackalOutline(OutlineKind::kJackal);
  const int part = FirstContactPart(jackal, {0.0, 0.0, 0.0}, post);
  ASSERT_GE(part, 0);
  EXPECT_EQ(jackal.parts[part].name, "wheel_fl");
  EXPECT_FALSE(Collides(JackalOutline(OutlineKind::kChassis), {0.0, 0.0, 0.0}, post));
  // One millimetre further out, nothing touches.
  EXPECT_FALSE(Collides(jackal, {0.0, -0.001, 0.0}, post));
}

TEST(RobotOutlineTest, PartsTurnWithTheRobot) {
  // Turned 90 degrees left at (1, 1): wheel fl is at (1 - 0.187795, 1 + 0.131).
  const RobotOutline jackal = JackalOutline(OutlineKind::kJackal);
  const geometry::OrientedBox box = jackal.parts[1].At({1.0, 1.0, M_PI / 2});
  EXPECT_NEAR(box.centre.x, 1.0 - 0.187795, 1e-12);
  EXPECT_NEAR(box.centre.y, 1.0 + 0.131, 1e-12);
  const std::vector<geometry::Circle> post = {
      {{1.0 - 0.187795 - 0.02 - 0.029, 1.131}, 0.03}};  // 1 mm in
  EXPECT_EQ(FirstContactPart(jackal, {1.0, 1.0, M_PI / 2}, post), 1);
  // Turned right instead, the rear right wheel stands there.
  EXPECT_EQ(FirstContactPart(jackal, {1.0, 1.0, -M_PI / 2}, post), 4);
  EXPECT_EQ(jackal.parts[4].name, "wheel_rr");
}

// Property: the outline collides exactly when some part's box is within the disc, and the
// part reported is the first such part in order, whatever the pose and the obstacles.
TEST(RobotOutlineTest, FirstContactIsTheFirstPartInOrderThatTouches) {
  common::Rng rng(7);
  const RobotOutline fenders = JackalOutline(OutlineKind::kFenders);
  for (int trial = 0; trial < 2000; ++trial) {
    const geometry::Pose2 pose{rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0),
                               rng.Uniform(-M_PI, M_PI)};
    std::vector<geometry::Circle> obstacles;
    for (int k = 0; k < 3; ++k) {
      obstacles.push_back(
          {{rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5)}, rng.Uniform(0.01, 0.2)});
    }
    int want = -1;
    for (size_t i = 0; i < fenders.parts.size() && want < 0; ++i) {
      for (const geometry::Circle& c : obstacles) {
        if (fenders.parts[i].At(pose).Distance(c.centre) <= c.radius) {
          want = static_cast<int>(i);
          break;
        }
      }
    }
    ASSERT_EQ(FirstContactPart(fenders, pose, obstacles), want) << trial;
  }
}

TEST(RobotOutlineTest, ValidateRejectsEmptyAndNonFiniteParts) {
  EXPECT_FALSE(RobotOutline{}.Validate().ok());
  RobotOutline bad = JackalOutline(OutlineKind::kJackal);
  bad.parts[2].width = NAN;
  EXPECT_FALSE(bad.Validate().ok());
  bad = JackalOutline(OutlineKind::kJackal);
  bad.parts[3].centre_x = INFINITY;
  EXPECT_FALSE(bad.Validate().ok());
}

}  // namespace
}  // namespace mirage::sim
