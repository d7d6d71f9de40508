#include "core/sim/barn_metric.h"

#include <gtest/gtest.h>

#include "tests/support/barn_dir.h"

#include "core/sim/barn_world.h"

namespace mirage::sim {
namespace {

const std::string kBarn = testing::BarnDir();

TEST(BarnMetricTest, ScoreFollowsTheChallengeFormula) {
  const double ot = 6.0;
  EXPECT_DOUBLE_EQ(BarnScore(true, 5.0, ot, 2.0), 0.5);      // faster than 2 OT: clipped
  EXPECT_DOUBLE_EQ(BarnScore(true, 24.0, ot, 2.0), 0.25);    // T = 4 OT
  EXPECT_DOUBLE_EQ(BarnScore(true, 24.0, ot, 4.0), 0.25);    // the 2022-2023 clip's maximum
  EXPECT_DOUBLE_EQ(BarnScore(true, 12.0, ot, 4.0), 0.25);    // under 4 OT: clipped there
  EXPECT_DOUBLE_EQ(BarnScore(true, 100.0, ot, 2.0), 0.125);  // over 8 OT: clipped at 8
  EXPECT_DOUBLE_EQ(BarnScore(false, 10.0, ot, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(BarnScore(true, 10.0, 0.0, 2.0), 0.0);
}

TEST(BarnMetricTest, CollisionIsFootprintContact) {
  const geometry::Footprint box{0.42, 0.31, 0.0, 0.0};  // the chassis: +-0.21 x +-0.155
  const std::vector<geometry::Circle> one{{{0.3, 0.0}, 0.075}};
  EXPECT_FALSE(Collides(box, {0.0, 0.0, 0.0}, one));       // 0.015 m clear ahead
  EXPECT_TRUE(Collides(box, {0.02, 0.0, 0.0}, one));       // 0.005 m overlap
  EXPECT_TRUE(Collides(box, {0.015, 0.0, 0.0}, one));      // exactly touching counts
  EXPECT_FALSE(Collides(box, {0.0, 0.0, M_PI / 2}, one));  // turned: the side is 0.155 away
  EXPECT_TRUE(Collides(box, {0.1, 0.0, M_PI / 2}, one));
  EXPECT_FALSE(Collides(box, {0.0, 0.0, 0.0}, {}));
}

TEST(BarnMetricTest, EveryWorldStartsFreeAndItsGoalIsOpen) {
  for (int index : {1, 2, 100, 200, 299}) {
    char name[64];
    std::snprintf(name, sizeof(name), "/worlds/world_%03d.txt", index);
    absl::StatusOr<BarnWorld> w = LoadBarnWorld(kBarn + name, kBarn + "/containment_walls.txt");
    ASSERT_TRUE(w.ok()) << w.status();
    const RobotOutline jackal = JackalOutline(OutlineKind::kJackal);
    EXPECT_FALSE(Collides(jackal, w->start, w->obstacles)) << index;
    EXPECT_FALSE(Collides(jackal, {w->goal.x, w->goal.y, 1.57}, w->obstacles)) << index;
  }
}

}  // namespace
}  // namespace mirage::sim
