// The robot's own check of remote commands against its newest scan.
#include "core/remote/onboard_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace mirage::remote {
namespace {

// A wall across the robot's path 'distance' metres ahead (the sensor at the base origin).
planning::Scan WallAhead(double distance) {
  planning::Scan scan{geometry::LidarSpec::Ust10lx(30.0), {}};
  for (int i = 0; i < scan.layout.beams; ++i) {
    const double c = std::cos(scan.layout.BeamAngle(i));
    scan.ranges.push_back(c > 0.05 ? static_cast<float>(distance / c)
                                   : std::numeric_limits<float>::infinity());
  }
  return scan;
}

planning::Scan Open() {
  return {geometry::LidarSpec::Ust10lx(30.0),
          std::vector<float>(720, std::numeric_limits<float>::infinity())};
}

TEST(OnboardCheckTest, ASafeCommandPassesUnchanged) {
  const Checked c = CheckCommand(planning::SafetyConfig{}, Open(), {1.5, 0.3}, 1);
  EXPECT_EQ(c.verdict, Verdict::kPassed);
  EXPECT_EQ(c.cmd.v, 1.5);
  EXPECT_EQ(c.cmd.w, 0.3);
  EXPECT_EQ(c.collision_probability, 0.0);
}

// "Full speed ahead" into a wall 0.6 m away: 2 m/s would reach it within the 0.5 s look-ahead;
// the robot slows to a speed that stops short.
TEST(OnboardCheckTest, FullSpeedAtAWallIsSlowedUntilSafe) {
  const planning::SafetyConfig config;
  const Checked c = CheckCommand(config, WallAhead(0.6), {2.0, 0.0}, 1);
  EXPECT_EQ(c.verdict, Verdict::kSlowed);
  EXPECT_LT(c.cmd.v, 1.0);
  EXPECT_GT(c.cmd.v, 0.0);
  EXPECT_LE(c.collision_probability, config.max_collision_probability);
}

TEST(OnboardCheckTest, NoSafeSpeedStopsTheRobot) {
  const Checked c = CheckCommand(planning::SafetyConfig{}, WallAhead(0.26), {1.0, 0.0}, 1);
  EXPECT_EQ(c.verdict, Verdict::kStopped);
  EXPECT_EQ(c.cmd.v, 0.0);
  EXPECT_EQ(c.cmd.w, 0.0);
  EXPECT_EQ(VerdictName(c.verdict), "stopped");
}

TEST(OnboardCheckTest, TheSameSeedGivesTheSameVerdict) {
  const planning::Scan wall = WallAhead(0.8);
  const Checked a = CheckCommand(planning::SafetyConfig{}, wall, {1.2, 0.2}, 9);
  const Checked b = CheckCommand(planning::SafetyConfig{}, wall, {1.2, 0.2}, 9);
  EXPECT_EQ(a.cmd.v, b.cmd.v);
  EXPECT_EQ(a.collision_probability, b.collision_probability);
}

}  // namespace
}  // namespace mirage::remote
