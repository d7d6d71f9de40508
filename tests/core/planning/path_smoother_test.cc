#include "core/planning/path_smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/rng.h"

namespace mirage::planning {
namespace {

TEST(ResamplePathTest, PointsAreEvenlySpacedAlongTheArc) {
  const std::vector<geometry::Vec2> path = {{0, 0}, {1, 0}, {1, 1}, {1.02, 1.0}, {3, 1}};
  const std::vector<geometry::Vec2> r = ResamplePath(path, 0.05);
  ASSERT_GT(r.size(), 60u);
  EXPECT_NEAR(r.front().x, 0.0, 1e-12);
  EXPECT_NEAR(r.back().x, 3.0, 1e-12);
  EXPECT_NEAR(r.back().y, 1.0, 1e-12);
  double arc = 0.0;
  for (size_t i = 1; i < path.size(); ++i) arc += (path[i] - path[i - 1]).Norm();
  EXPECT_NEAR(static_cast<double>(r.size() - 1) * 0.05, arc, 0.05);
  for (size_t i = 1; i + 1 < r.size(); ++i) {
    EXPECT_LE((r[i] - r[i - 1]).Norm(), 0.05 + 1e-9);
  }
}

// Found by fuzz/plan_request_fuzzer: a finite point a long way off (a goal 1e12 m away) made
// the resampling produce one point per 5 cm of it, without end. The length cap bounds it, and
// the points it keeps are the ones the whole path gives.
TEST(ResamplePathTest, MaxLengthBoundsTheOutputAndKeepsItsPrefix) {
  const std::vector<geometry::Vec2> path = {{0, 0}, {1, 0}, {1e12, 3e11}};
  const std::vector<geometry::Vec2> capped = ResamplePath(path, 0.05, 4.0);
  EXPECT_LE(capped.size(), static_cast<size_t>(4.0 / 0.05) + 2);
  double arc = 0.0;
  for (size_t i = 1; i < capped.size(); ++i) arc += (capped[i] - capped[i - 1]).Norm();
  EXPECT_GE(arc, 4.0);
  EXPECT_LE(arc, 4.0 + 0.05 + 1e-9);
  const std::vector<geometry::Vec2> near = {{0, 0}, {1, 0}, {3, 2}};
  const std::vector<geometry::Vec2> whole = ResamplePath(near, 0.05);
  const std::vector<geometry::Vec2> prefix = ResamplePath(near, 0.05, 1.5);
  ASSERT_LT(prefix.size(), whole.size());
  for (size_t i = 0; i < prefix.size(); ++i) {
    EXPECT_EQ(prefix[i].x, whole[i].x);
    EXPECT_EQ(prefix[i].y, whole[i].y);
  }
}

TEST(SavitzkyGolayTest, CubicsPassThroughUnchanged) {
  // A cubic is its own degree-3 least-squares fit in every window, ends included.
  std::vector<geometry::Vec2> path;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.05 * i;
    path.push_back({t, 0.3 * t * t * t - 0.5 * t * t + 0.2 * t});
  }
  const std::vector<geometry::Vec2> s = SavitzkyGolay(path, 19, 3);
  ASSERT_EQ(s.size(), path.size());
  for (size_t i = 0; i < path.size(); ++i) {
    EXPECT_NEAR(s[i].x, path[i].x, 1e-9) << i;
    EXPECT_NEAR(s[i].y, path[i].y, 1e-9) << i;
  }
}

TEST(SavitzkyGolayTest, RemovesZigZagFromAGridPath) {
  // A staircase like an 8-connected grid path, smoothed towards the straight diagonal.
  std::vector<geometry::Vec2> path;
  common::Rng rng(5);
  for (int i = 0; i < 80; ++i) {
    const double t = 0.05 * i;
    path.push_back({t, t + 0.02 * rng.Normal()});
  }
  const std::vector<geometry::Vec2> s = SavitzkyGolay(path, 19, 3);
  double before = 0.0, after = 0.0;
  for (size_t i = 0; i < path.size(); ++i) {
    before += std::pow(path[i].y - path[i].x, 2);
    after += std::pow(s[i].y - s[i].x, 2);
  }
  EXPECT_LT(after, 0.3 * before);
}

TEST(SavitzkyGolayTest, ShortPathsUseASmallerWindowOrStayAsTheyAre) {
  const std::vector<geometry::Vec2> four = {{0, 0}, {1, 0.1}, {2, -0.1}, {3, 0}};
  const std::vector<geometry::Vec2> same = SavitzkyGolay(four, 19, 3);
  ASSERT_EQ(same.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(same[i].y, four[i].y);
  std::vector<geometry::Vec2> seven;
  for (int i = 0; i < 7; ++i) seven.push_back({0.05 * i, 0.02 * i * i});
  const std::vector<geometry::Vec2> s = SavitzkyGolay(seven, 19, 3);
  for (size_t i = 0; i < 7; ++i) EXPECT_NEAR(s[i].y, seven[i].y, 1e-9) << "a quadratic is exact";
}

}  // namespace
}  // namespace mirage::planning
