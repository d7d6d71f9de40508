#include "core/sim/lidar_simulator.h"

#include <gtest/gtest.h>

#include "tests/support/barn_dir.h"

#include <cmath>

#include "core/geometry/ray_cast.h"
#include "core/sim/barn_world.h"

namespace mirage::sim {
namespace {

const std::string kBarn = testing::BarnDir();

TEST(LidarSimulatorTest, ExactRangesWithoutNoise) {
  const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  LidarSimulator lidar(spec, 0.0);
  common::Rng rng(1);
  std::vector<float> ranges;
  // A cylinder 2 m ahead of a robot at (1, 1) facing +y.
  lidar.Scan({1.0, 1.0, M_PI / 2}, {{{1.0, 3.0}, 0.075}}, rng, &ranges);
  ASSERT_EQ(ranges.size(), 720u);
  const int ahead = 360;  // beams 359 and 360 straddle the x axis
  // That beam is half an increment off the axis: it meets the circle slightly off-centre.
  const double off = 2.0 * std::sin(spec.BeamAngle(ahead));
  EXPECT_NEAR(ranges[ahead],
              2.0 * std::cos(spec.BeamAngle(ahead)) - std::sqrt(0.075 * 0.075 - off * off), 1e-5);
  EXPECT_TRUE(std::isinf(ranges[0])) << "nothing behind: no return";
  int hits = 0;
  for (float r : ranges) hits += std::isfinite(r);
  EXPECT_GT(hits, 2);
  EXPECT_LT(hits, 20);
}

TEST(LidarSimulatorTest, MountOffsetAndRangeLimit) {
  geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(2.0);
  spec.mount = {0.2, 0.0, 0.0};
  LidarSimulator lidar(spec, 0.0);
  common::Rng rng(1);
  std::vector<float> ranges;
  lidar.Scan({0.0, 0.0, 0.0}, {{{1.5, 0.0}, 0.1}}, rng, &ranges);
  EXPECT_NEAR(ranges[360], 1.5 - 0.1 - 0.2, 2e-3);
  lidar.Scan({0.0, 0.0, 0.0}, {{{2.5, 0.0}, 0.1}}, rng, &ranges);
  EXPECT_TRUE(std::isinf(ranges[360])) << "beyond range_max";
}

TEST(LidarSimulatorTest, MatchesBruteForceInABarnWorld) {
  absl::StatusOr<BarnWorld> loaded =
      LoadBarnWorld(kBarn + "/worlds/world_001.txt", kBarn + "/containment_walls.txt");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const BarnWorld& w = *loaded;
  const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  LidarSimulator lidar(spec, 0.0);
  common::Rng rng(2);
  std::vector<float> ranges;
  for (const geometry::Pose2 pose :
       {w.start, geometry::Pose2{-2.0, 6.5, 1.0}, geometry::Pose2{-3.0, 8.0, -2.0}}) {
    lidar.Scan(pose, w.obstacles, rng, &ranges);
    for (int i = 0; i < spec.beams; ++i) {
      const double a = pose.yaw + spec.BeamAngle(i);
      const geometry::Ray ray{pose.Position(), {std::cos(a), std::sin(a)}};
      double best = geometry::kNoHit;
      for (const auto& c : w.obstacles) best = std::min(best, geometry::RayCast(ray, c));
      if (best > spec.range_max) {
        EXPECT_TRUE(std::isinf(ranges[i])) << "beam " << i;
      } else {
        EXPECT_NEAR(ranges[i], best, 1e-4) << "beam " << i;
      }
    }
  }
}

TEST(LidarSimulatorTest, NoiseHasTheConfiguredSpread) {
  const geometry::LidarSpec spec = geometry::LidarSpec::Ust10lx(30.0);
  LidarSimulator lidar(spec, 0.01);
  common::Rng rng(3);
  std::vector<float> ranges;
  // A wall of cylinders 1 m ahead seen by many beams; collect deviations over many scans.
  std::vector<geometry::Circle> wall;
  for (double y = -0.5; y <= 0.5; y += 0.01) wall.push_back({{1.0, y}, 0.005});
  LidarSimulator exact(spec, 0.0);
  std::vector<float> truth;
  exact.Scan({}, wall, rng, &truth);
  double sum = 0, sq = 0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    lidar.Scan({}, wall, rng, &ranges);
    for (int i = 0; i < spec.beams; ++i) {
      if (!std::isfinite(truth[i])) continue;
      const double d = ranges[i] - truth[i];
      sum += d;
      sq += d * d;
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(sum / n, 0.0, 1e-3);
  EXPECT_NEAR(std::sqrt(sq / n), 0.01, 1e-3);
}

}  // namespace
}  // namespace mirage::sim
