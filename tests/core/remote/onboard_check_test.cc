// The robot's own check of remote commands against its newest scan: follow a period, then brake.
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

Motion MovingAt(double v) { return Motion{robot::Twist{v, 0.0}, robot::Limits{}, 0.05}; }

// Where a robot at 'v' that follows 'cmd' for a period and then brakes stops (x, metres).
double StopsAt(double v, double cmd_v) {
  const robot::Limits limits;
  robot::Twist vel{v, 0.0};
  double x = 0.0;
  for (double t = 0.0; t < 10.0; t += 0.025) {
    vel = limits.Step(vel, t < 0.05 - 1e-9 ? robot::Twist{cmd_v, 0.0} : robot::Twist{}, 0.025);
    x += vel.v * 0.025;
    if (t > 0.05 && vel.v == 0.0) break;
  }
  return x;
}

TEST(OnboardCheckTest, ASafeCommandPassesUnchanged) {
  const Checked c = CheckCommand(OnboardCheckConfig(), Open(), MovingAt(1.0), {1.5, 0.3});
  EXPECT_EQ(c.verdict, Verdict::kPassed);
  EXPECT_EQ(c.cmd.v, 1.5);
  EXPECT_EQ(c.cmd.w, 0.3);
}

// "Full speed ahead" into a wall: a robot at 1.5 m/s told 2 m/s would reach 1.6 m/s and then
// need 0.64 m to stop (2 m/s^2); with the wall 0.92 m ahead of the base (0.68 m ahead of its
// front and padding) that is not safe. The check slows the command to one the robot can follow
// for a period and still stop short. (It looks one period ahead: the next cycle checks again.)
TEST(OnboardCheckTest, FullSpeedAtAWallIsSlowedToWhatStopsShort) {
  const planning::SafetyConfig config = OnboardCheckConfig();
  const double front = 0.5 * config.footprint.length + config.footprint.padding;
  const Checked c = CheckCommand(config, WallAhead(0.92), MovingAt(1.5), {2.0, 0.0});
  EXPECT_EQ(c.verdict, Verdict::kSlowed);
  EXPECT_LT(c.cmd.v, 1.6);
  EXPECT_LT(StopsAt(1.5, c.cmd.v) + front, 0.92);
  EXPECT_GT(StopsAt(1.5, 2.0) + front, 0.92);
}

// The measured speed counts, not only the command's: a robot already at 2 m/s 0.9 m from a
// wall cannot stop in time whatever it is told - the command is cut to zero at once.
TEST(OnboardCheckTest, TheRobotsOwnSpeedCounts) {
  const Checked slow =
      CheckCommand(OnboardCheckConfig(), WallAhead(0.9), MovingAt(2.0), {0.1, 0.0});
  EXPECT_EQ(slow.verdict, Verdict::kStopped);
  EXPECT_EQ(slow.cmd.v, 0.0);
  const Checked at_rest =
      CheckCommand(OnboardCheckConfig(), WallAhead(0.9), MovingAt(0.0), {0.1, 0.0});
  EXPECT_EQ(at_rest.verdict, Verdict::kPassed);
}

// At 0.3 m/s with the wall 2 cm ahead of the bare front the robot cannot stop in time (it needs
// about 3.5 cm): every forward command and the turn in place (it still coasts while braking)
// fail, padded or bare; zero at once.
TEST(OnboardCheckTest, WithNothingSafeTheCommandIsZero) {
  const planning::SafetyConfig config = OnboardCheckConfig();
  const double front = 0.5 * config.footprint.length;
  for (const robot::Twist cmd : {robot::Twist{1.0, 0.0}, robot::Twist{1.0, 0.5}}) {
    const Checked stop = CheckCommand(config, WallAhead(front + 0.02), MovingAt(0.3), cmd);
    EXPECT_EQ(stop.verdict, Verdict::kStopped);
    EXPECT_EQ(stop.cmd.v, 0.0);
    EXPECT_EQ(stop.cmd.w, 0.0);
  }
  EXPECT_EQ(VerdictName(Verdict::kStopped), "stopped");
  EXPECT_EQ(VerdictName(Verdict::kTurning), "turning");
}

TEST(OnboardCheckTest, NonFiniteCommandsStopAndHugeOnesAreClampedFirst) {
  for (const robot::Twist cmd : {robot::Twist{std::nan(""), 0.0}, robot::Twist{0.5, INFINITY},
                                 robot::Twist{-INFINITY, 1.0}}) {
    const Checked c = CheckCommand(OnboardCheckConfig(), Open(), MovingAt(0.5), cmd);
    EXPECT_EQ(c.verdict, Verdict::kStopped);
    EXPECT_EQ(c.cmd.v, 0.0);
    EXPECT_EQ(c.cmd.w, 0.0);
  }
  const Checked huge = CheckCommand(OnboardCheckConfig(), Open(), MovingAt(0.5), {1e300, -1e300});
  EXPECT_EQ(huge.cmd.v, robot::Limits{}.v_max);
  EXPECT_EQ(huge.cmd.w, -robot::Limits{}.w_max);
}

// The scan is old: the robot has moved on since. At 1 m/s, 0.1 s after a scan with a wall
// 0.55 m ahead, it is 10 cm closer than the scan's pose says.
TEST(OnboardCheckTest, TheScansAgeCounts) {
  Motion fresh = MovingAt(1.0);
  Motion old = fresh;
  old.since_scan_s = 0.1;
  EXPECT_EQ(CheckCommand(OnboardCheckConfig(), WallAhead(0.55), fresh, {1.0, 0.0}).verdict,
            Verdict::kPassed);
  EXPECT_NE(CheckCommand(OnboardCheckConfig(), WallAhead(0.55), old, {1.0, 0.0}).verdict,
            Verdict::kPassed);
}

// Already inside the 1 cm padding (a post grazing the outline): nothing that keeps the padded
// outline clear exists, so the robot stops - it does not creep along the post on its bare
// outline - until a plan turns it away.
TEST(OnboardCheckTest, InsideThePaddingTheRobotStops) {
  const planning::SafetyConfig config = OnboardCheckConfig();
  const double front = 0.5 * config.footprint.length;
  const planning::Scan close = WallAhead(front + 0.005);
  for (const robot::Twist cmd : {robot::Twist{0.2, 0.0}, robot::Twist{0.05, 0.0}}) {
    const Checked c = CheckCommand(config, close, MovingAt(0.0), cmd);
    EXPECT_EQ(c.verdict, Verdict::kStopped) << cmd.v;
  }
}

}  // namespace
}  // namespace mirage::remote
