#include "core/common/rng.h"

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "gtest/gtest.h"

namespace mirage::common {
namespace {

std::vector<uint64_t> Draw(uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<uint64_t> out;
  out.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) out.push_back(rng.Next());
  return out;
}

TEST(RngTest, SameSeedGivesSameStream) {
  for (uint64_t seed : {0ULL, 1ULL, 42ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    EXPECT_EQ(Draw(seed, 1000), Draw(seed, 1000)) << "seed " << seed;
  }
}

TEST(RngTest, SameSeedGivesSameDoublesAndInts) {
  Rng a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.Uniform(), b.Uniform());
    ASSERT_EQ(a.UniformInt(-5, 17), b.UniformInt(-5, 17));
    ASSERT_EQ(a.Normal(), b.Normal());
    ASSERT_EQ(a.Bernoulli(0.3), b.Bernoulli(0.3));
  }
}

// Golden value: SplitMix64 seeded with 1234567 yields 6457827717110365317, 3203168211198807973,
// 9817491932198370423, 4593380528125082431 (published reference outputs); xoshiro256++'s first
// output is rotl(s0 + s3, 23) + s0.
TEST(RngTest, MatchesReferenceXoshiroSeededBySplitMix) {
  const uint64_t s0 = 6457827717110365317ULL, s3 = 4593380528125082431ULL;
  const uint64_t sum = s0 + s3;
  const uint64_t expected = ((sum << 23) | (sum >> 41)) + s0;
  Rng rng(1234567);
  EXPECT_EQ(rng.Next(), expected);
}

TEST(RngTest, DifferentSeedsDiffer) {
  const std::vector<uint64_t> base = Draw(1, 100);
  for (uint64_t seed = 2; seed < 50; ++seed) {
    const std::vector<uint64_t> other = Draw(seed, 100);
    int equal = 0;
    for (size_t i = 0; i < base.size(); ++i) equal += base[i] == other[i] ? 1 : 0;
    EXPECT_EQ(equal, 0) << "seed " << seed;
  }
}

TEST(RngTest, StreamIsNotTrivial) {
  const std::vector<uint64_t> v = Draw(123, 10000);
  const std::set<uint64_t> distinct(v.begin(), v.end());
  EXPECT_EQ(distinct.size(), v.size());
  // Each bit is set about half the time.
  for (int bit = 0; bit < 64; ++bit) {
    int ones = 0;
    for (uint64_t x : v) ones += static_cast<int>((x >> bit) & 1);
    EXPECT_NEAR(ones, 5000, 300) << "bit " << bit;
  }
}

TEST(RngTest, UniformIsInHalfOpenUnitInterval) {
  Rng rng(99);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
  EXPECT_NEAR(sum / n, 0.5, 0.01);
}

TEST(RngTest, UniformRangeStaysInRange) {
  Rng rng(5);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.Uniform(-3.0, 2.5);
    ASSERT_GE(u, -3.0);
    ASSERT_LT(u, 2.5);
  }
}

TEST(RngTest, UniformIntHitsBothInclusiveEnds) {
  Rng rng(11);
  const int64_t lo = -3, hi = 4;
  std::vector<int> counts(static_cast<size_t>(hi - lo + 1), 0);
  for (int i = 0; i < 8000; ++i) {
    const int64_t x = rng.UniformInt(lo, hi);
    ASSERT_GE(x, lo);
    ASSERT_LE(x, hi);
    ++counts[static_cast<size_t>(x - lo)];
  }
  for (size_t i = 0; i < counts.size(); ++i) {
    EXPECT_NEAR(counts[i], 1000, 150) << "value " << lo + static_cast<int64_t>(i);
  }
}

TEST(RngTest, UniformIntDegenerateAndFullRanges) {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(rng.UniformInt(9, 9), 9);
  // The full int64 range: span wraps to 0 and the raw value is used; both signs appear.
  bool negative = false, positive = false;
  for (int i = 0; i < 100; ++i) {
    const int64_t x = rng.UniformInt(INT64_MIN, INT64_MAX);
    negative |= x < 0;
    positive |= x > 0;
  }
  EXPECT_TRUE(negative);
  EXPECT_TRUE(positive);
  // A span over 2^63 (hi - lo overflows int64) still stays within the bounds.
  const int64_t lo = INT64_MIN / 2 - 1000, hi = INT64_MAX / 2 + 1000;
  negative = positive = false;
  for (int i = 0; i < 1000; ++i) {
    const int64_t x = rng.UniformInt(lo, hi);
    ASSERT_GE(x, lo);
    ASSERT_LE(x, hi);
    negative |= x < 0;
    positive |= x > 0;
  }
  EXPECT_TRUE(negative);
  EXPECT_TRUE(positive);
}

TEST(RngTest, NormalHasZeroMeanAndUnitVariance) {
  Rng rng(2024);
  const int n = 100000;
  double sum = 0.0, sum2 = 0.0;
  int beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    beyond3 += std::abs(x) > 3.0 ? 1 : 0;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(var, 1.0, 0.03);
  // P(|x| > 3) = 0.27%.
  EXPECT_NEAR(beyond3, 270, 80);
}

TEST(RngTest, BernoulliFrequency) {
  Rng rng(8);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += rng.Bernoulli(0.25) ? 1 : 0;
  EXPECT_NEAR(hits, 25000, 600);
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(rng.Bernoulli(0.0));
    EXPECT_TRUE(rng.Bernoulli(1.0));
  }
}

TEST(RngTest, DeriveSeedIsDeterministicAndGivesDistinctStreams) {
  EXPECT_EQ(Rng::DeriveSeed(17, 3), Rng::DeriveSeed(17, 3));
  std::set<uint64_t> seeds;
  std::set<uint64_t> first_values;
  for (uint64_t base : {0ULL, 1ULL, 17ULL}) {
    for (uint64_t stream = 0; stream < 100; ++stream) {
      const uint64_t s = Rng::DeriveSeed(base, stream);
      seeds.insert(s);
      Rng rng(s);
      first_values.insert(rng.Next());
    }
  }
  EXPECT_EQ(seeds.size(), 300u);
  EXPECT_EQ(first_values.size(), 300u);
  // A derived stream differs from the parent stream.
  EXPECT_NE(Draw(17, 10), Draw(Rng::DeriveSeed(17, 0), 10));
}

TEST(RngTest, DerivedStreamsAreUncorrelated) {
  Rng a(Rng::DeriveSeed(5, 0)), b(Rng::DeriveSeed(5, 1));
  const int n = 50000;
  double sab = 0.0;
  for (int i = 0; i < n; ++i) sab += (a.Uniform() - 0.5) * (b.Uniform() - 0.5);
  // Covariance of independent U(0,1) is 0; its standard error here is about 1/(12 sqrt(n)).
  EXPECT_NEAR(sab / n, 0.0, 0.003);
}

}  // namespace
}  // namespace mirage::common
