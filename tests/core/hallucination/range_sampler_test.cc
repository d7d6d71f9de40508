#include "core/hallucination/range_sampler.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/hallucination/hallucinator.h"
#include "tests/support/test_plans.h"

namespace mirage::hallucination {
namespace {

// Random per-beam envelopes min <= max within [0.2, 2.5].
void RandomEnvelope(common::Rng& rng, int beams, std::vector<float>* lo, std::vector<float>* hi) {
  lo->resize(beams);
  hi->resize(beams);
  for (int i = 0; i < beams; ++i) {
    const double a = rng.Uniform(0.2, 2.5), b = rng.Uniform(0.2, 2.5);
    (*lo)[i] = static_cast<float>(std::min(a, b));
    (*hi)[i] = static_cast<float>(std::max(a, b));
  }
}

TEST(RangeSamplerTest, SamplesStayWithinTheEnvelope) {
  common::Rng rng(1);
  const geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  RangeSampler sampler(lidar, SamplerConfig{});
  std::vector<float> lo, hi, out(lidar.beams);
  for (int trial = 0; trial < 200; ++trial) {
    RandomEnvelope(rng, lidar.beams, &lo, &hi);
    sampler.SetBounds(lo.data(), hi.data(), {rng.Uniform(-0.5, 2.0), rng.Uniform(-1.5, 1.5)});
    sampler.Sample(rng, out.data());
    for (int i = 0; i < lidar.beams; ++i) {
      ASSERT_GE(out[i], lo[i]) << "trial " << trial << " beam " << i;
      ASSERT_LE(out[i], hi[i]) << "trial " << trial << " beam " << i;
      ASSERT_GE(out[i], sampler.lower()[i]);
    }
  }
}

TEST(RangeSamplerTest, ClearanceKeepsObstaclesAwayAheadOfTheMotion) {
  common::Rng rng(2);
  const geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  SamplerConfig config;
  config.free_probability = 0.0;
  RangeSampler sampler(lidar, config);
  const std::vector<float> lo(lidar.beams, 0.3f), hi(lidar.beams, 2.5f);
  std::vector<float> out(lidar.beams);
  sampler.SetBounds(lo.data(), hi.data(), {0.8, 0.0});
  for (int trial = 0; trial < 50; ++trial) {
    sampler.Sample(rng, out.data());
    for (int i = 0; i < lidar.beams; ++i) {
      const double a = lidar.BeamAngle(i);
      if (std::abs(a) <= M_PI / 3 - 1e-9) {
        ASSERT_GE(out[i], 0.8f) << "beam " << i << " inside the cone";
      }
    }
  }
  // Outside the cone obstacles may come closer.
  bool closer = false;
  for (int trial = 0; trial < 50 && !closer; ++trial) {
    sampler.Sample(rng, out.data());
    for (int i = 0; i < lidar.beams; ++i) {
      if (std::abs(lidar.BeamAngle(i)) > M_PI / 3 + 0.05 && out[i] < 0.7f) closer = true;
    }
  }
  EXPECT_TRUE(closer);
  // Reversing: the cone is behind. The LiDAR sees only +-135 degrees, the cone's edges.
  sampler.SetBounds(lo.data(), hi.data(), {-0.5, 0.0});
  sampler.Sample(rng, out.data());
  EXPECT_GE(out[0], 0.5f);
  // The clearance never pushes a range above the max (the minimal set is a hard limit).
  const std::vector<float> tight(lidar.beams, 0.4f);
  sampler.SetBounds(lo.data(), tight.data(), {2.0, 0.0});
  sampler.Sample(rng, out.data());
  for (float r : out) EXPECT_LE(r, 0.4f);
}

TEST(RangeSamplerTest, NeighbouringBeamsAreContinuous) {
  common::Rng rng(3);
  const geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  SamplerConfig config;
  RangeSampler sampler(lidar, config);
  const std::vector<float> lo(lidar.beams, 0.2f), hi(lidar.beams, 2.5f);
  std::vector<float> out(lidar.beams);
  sampler.SetBounds(lo.data(), hi.data(), {0.0, 0.0});
  int jumps = 0, pairs = 0;
  for (int trial = 0; trial < 100; ++trial) {
    sampler.Sample(rng, out.data());
    for (int i = 1; i < lidar.beams; ++i, ++pairs) {
      if (std::abs(out[i] - out[i - 1]) > 0.1f) ++jumps;
    }
  }
  // Runs of 8..80 beams: big jumps happen only at run boundaries (about 1 pair in 44).
  EXPECT_LT(static_cast<double>(jumps) / pairs, 0.05);
  EXPECT_GT(jumps, 0);
}

TEST(RangeSamplerTest, FreeProbabilityExtremes) {
  common::Rng rng(4);
  const geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  const std::vector<float> lo(lidar.beams, 0.2f), hi(lidar.beams, 2.5f);
  std::vector<float> out(lidar.beams);
  SamplerConfig all_free;
  all_free.free_probability = 1.0;
  RangeSampler free_sampler(lidar, all_free);
  free_sampler.SetBounds(lo.data(), hi.data(), {0.0, 0.0});
  free_sampler.Sample(rng, out.data());
  for (float r : out) EXPECT_FLOAT_EQ(r, 2.5f);
  SamplerConfig none_free;
  none_free.free_probability = 0.0;
  RangeSampler busy(lidar, none_free);
  busy.SetBounds(lo.data(), hi.data(), {0.0, 0.0});
  busy.Sample(rng, out.data());
  int below = 0;
  for (float r : out) below += r < 2.4f;
  EXPECT_GT(below, lidar.beams / 2);
}

TEST(RangeSamplerTest, SameSeedSameScan) {
  const geometry::LidarSpec lidar = geometry::LidarSpec::Ust10lx(2.5);
  RangeSampler sampler(lidar, SamplerConfig{});
  const std::vector<float> lo(lidar.beams, 0.2f), hi(lidar.beams, 2.5f);
  sampler.SetBounds(lo.data(), hi.data(), {0.4, 0.0});
  std::vector<float> a(lidar.beams), b(lidar.beams), c(lidar.beams);
  common::Rng r1(9), r2(9), r3(10);
  sampler.Sample(r1, a.data());
  sampler.Sample(r2, b.data());
  sampler.Sample(r3, c.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(RangeSamplerTest, SampledObstaclePointsNeverFallInsideTheSweptFootprint) {
  common::Rng rng(6);
  HallucinationConfig config;
  config.technique = data::Technique::kMinimal;
  Hallucinator h(config);
  HallucinatedScan scan;
  const geometry::BeamFan fan(config.lidar);
  std::vector<float> scans(static_cast<size_t>(config.lidar.beams) * 4);
  for (int trial = 0; trial < 40; ++trial) {
    const Plan plan = testing::DrivePlan(testing::RandomArcs(rng, 2.75, 0.15, 4.5));
    h.Minimal(plan, &scan);
    h.SampleScans(scan, {0.4, 0.0}, 4, rng, scans.data());
    for (size_t k = 0; k < scans.size(); ++k) {
      const int i = static_cast<int>(k % config.lidar.beams);
      const float r = scans[k];
      ASSERT_GE(r, scan.exits.exit[i]);
      ASSERT_LE(r, scan.max_range[i]);
      if (r >= config.lidar.range_max) continue;  // no return: no obstacle point
      const geometry::Ray ray = fan.BeamRay(i);
      ASSERT_FALSE(scan.swept.Contains(ray.origin + ray.direction * r, -1e-5))
          << "trial " << trial << " beam " << i << " range " << r;
    }
  }
}

TEST(RangeSamplerTest, ValidateRejectsNonsense) {
  SamplerConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.min_run_beams = 0;
  EXPECT_FALSE(c.Validate().ok());
  c = SamplerConfig{};
  c.max_run_beams = 2;
  EXPECT_FALSE(c.Validate().ok());
  c = SamplerConfig{};
  c.free_probability = 1.5;
  EXPECT_FALSE(c.Validate().ok());
}

}  // namespace
}  // namespace mirage::hallucination
