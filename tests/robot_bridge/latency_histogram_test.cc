#include "robot_bridge/latency_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

namespace mirage::robot_bridge {
namespace {

using H = LatencyHistogram;

// The exact nearest-rank percentile of 'v' (sorted), as the bridge computed it before.
double ExactPercentile(const std::vector<double>& sorted, double p) {
  const size_t n = sorted.size();
  const size_t rank =
      std::clamp<size_t>(static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(n))), 1, n);
  return sorted[rank - 1];
}

// The documented precision: kRelativeError from 1 us to 60 s, 1 us below.
double Allowed(double exact) { return exact < H::kMinMs ? H::kMinMs : H::kRelativeError * exact; }

void ExpectPercentilesWithinBound(std::vector<double> values, const char* what) {
  H h;
  for (double v : values) h.Record(v);
  std::sort(values.begin(), values.end());
  ASSERT_EQ(h.count(), static_cast<int64_t>(values.size()));
  EXPECT_EQ(h.min_ms(), values.front()) << what;
  EXPECT_EQ(h.max_ms(), values.back()) << what;
  for (double p : {0.01, 1.0, 5.0, 10.0, 25.0, 50.0, 75.0, 90.0, 95.0, 99.0, 99.9, 99.99, 100.0}) {
    const double exact = ExactPercentile(values, p);
    EXPECT_NEAR(h.Percentile(p), exact, Allowed(exact)) << what << " p" << p;
  }
}

TEST(LatencyHistogramTest, BucketsAreLogSpacedFrom1UsTo60SWithinTheDocumentedError) {
  EXPECT_EQ(H::BucketLowerMs(0), 0.0);
  EXPECT_EQ(H::BucketLowerMs(1), H::kMinMs);
  EXPECT_EQ(H::BucketLowerMs(H::kLogBuckets + 1), H::kMaxMs);
  for (int b = 1; b <= H::kLogBuckets; ++b) {
    const double lo = H::BucketLowerMs(b), hi = H::BucketLowerMs(b + 1);
    ASSERT_LT(lo, hi) << b;
    // The geometric middle of [lo, hi) is within the error of every value in it.
    EXPECT_LE(std::sqrt(hi / lo) - 1.0, H::kRelativeError) << b;
    EXPECT_NEAR(hi / lo, 1.02, 1e-3) << b;
  }
  // Every edge belongs to the bucket above it, the value just below to the bucket below.
  for (int b = 1; b <= H::kLogBuckets + 1; ++b) {
    const double lo = H::BucketLowerMs(b);
    EXPECT_EQ(H::BucketOf(lo), b);
    EXPECT_EQ(H::BucketOf(std::nextafter(lo, 0.0)), b - 1);
  }
  EXPECT_EQ(H::BucketOf(0.0), 0);
  EXPECT_EQ(H::BucketOf(1e12), H::kLogBuckets + 1);
  EXPECT_EQ(H::BucketOf(std::numeric_limits<double>::infinity()), H::kLogBuckets + 1);
}

TEST(LatencyHistogramTest, NoSamplesGivesZeros) {
  const H h;
  EXPECT_EQ(h.count(), 0);
  for (double p : {0.0, 1.0, 50.0, 99.0, 100.0}) EXPECT_EQ(h.Percentile(p), 0.0) << p;
  EXPECT_EQ(h.min_ms(), 0.0);
  EXPECT_EQ(h.max_ms(), 0.0);
  EXPECT_EQ(h.mean_ms(), 0.0);
  EXPECT_EQ(h.sum_ms(), 0.0);
}

TEST(LatencyHistogramTest, OneSampleIsExactAtEveryPercentile) {
  for (double v : {0.0, 0.0004, 0.001, 3.14159, 1234.5, 6e4, 1e7}) {
    H h;
    h.Record(v);
    for (double p : {0.0, 0.1, 50.0, 99.0, 100.0}) EXPECT_EQ(h.Percentile(p), v) << v << " p" << p;
    EXPECT_EQ(h.min_ms(), v);
    EXPECT_EQ(h.max_ms(), v);
    EXPECT_EQ(h.mean_ms(), v);
  }
}

TEST(LatencyHistogramTest, ZerosAndValuesBelowOneMicrosecondAreWithinOneMicrosecond) {
  H zeros;
  for (int i = 0; i < 1000; ++i) zeros.Record(0.0);
  EXPECT_EQ(zeros.Percentile(50), 0.0);
  EXPECT_EQ(zeros.Percentile(99), 0.0);

  std::vector<double> mixed;
  for (int i = 0; i < 600; ++i) mixed.push_back(0.0);
  for (int i = 0; i < 300; ++i) mixed.push_back(0.0001 * (i % 10));  // 0 .. 0.9 us
  for (int i = 0; i < 100; ++i) mixed.push_back(2.0 + 0.01 * i);
  ExpectPercentilesWithinBound(mixed, "zeros and sub-microsecond");
}

TEST(LatencyHistogramTest, NegativeCountsAsZeroAndNanIsIgnored) {
  H h;
  h.Record(-5.0);
  h.Record(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(h.count(), 1);
  EXPECT_EQ(h.Percentile(50), 0.0);
  EXPECT_EQ(h.min_ms(), 0.0);
  h.Record(4.0);
  EXPECT_EQ(h.count(), 2);
  EXPECT_EQ(h.sum_ms(), 4.0);
  EXPECT_EQ(h.Percentile(100), 4.0);
}

TEST(LatencyHistogramTest, ValuesBeyondTheTopBucketReportTheLargestSeen) {
  H h;
  for (int i = 0; i < 90; ++i) h.Record(10.0);
  for (int i = 0; i < 9; ++i) h.Record(7e4 + i);  // 70 s: beyond 60 s
  h.Record(1e9);
  EXPECT_NEAR(h.Percentile(50), 10.0, 10.0 * H::kRelativeError);
  EXPECT_NEAR(h.Percentile(90), 10.0, 10.0 * H::kRelativeError);
  // The 91st..100th values are beyond 60 s: reported as the largest, an upper bound.
  EXPECT_EQ(h.Percentile(95), 1e9);
  EXPECT_EQ(h.Percentile(100), 1e9);
  EXPECT_EQ(h.max_ms(), 1e9);

  H inf;
  inf.Record(1.0);
  inf.Record(std::numeric_limits<double>::infinity());
  EXPECT_EQ(inf.count(), 2);
  EXPECT_EQ(inf.Percentile(50), 1.0);
  EXPECT_EQ(inf.Percentile(100), std::numeric_limits<double>::infinity());
}

TEST(LatencyHistogramTest, PercentileOutsideZeroToHundredClampsAsBefore) {
  H h;
  for (double v : {5.0, 1.0, 3.0, 2.0, 4.0}) h.Record(v);
  EXPECT_EQ(h.Percentile(0.0), 1.0);
  EXPECT_EQ(h.Percentile(-10.0), 1.0);
  EXPECT_EQ(h.Percentile(std::numeric_limits<double>::quiet_NaN()), 1.0);
  EXPECT_EQ(h.Percentile(100.0), 5.0);
  EXPECT_EQ(h.Percentile(250.0), 5.0);
  EXPECT_NEAR(h.Percentile(50.0), 3.0, 3.0 * H::kRelativeError);  // rank 3 of 5
  EXPECT_NEAR(h.Percentile(41.0), 3.0, 3.0 * H::kRelativeError);  // ceil(2.05) = 3
  EXPECT_NEAR(h.Percentile(40.0), 2.0, 2.0 * H::kRelativeError);  // rank 2
  EXPECT_DOUBLE_EQ(h.mean_ms(), 3.0);
}

TEST(LatencyHistogramTest, PercentilesOfKnownDistributionsAreWithinTheDocumentedError) {
  std::mt19937_64 rng(14);
  const int n = 100000;
  std::vector<double> v(n);

  std::uniform_real_distribution<double> uniform(1.0, 100.0);
  for (double& x : v) x = uniform(rng);
  ExpectPercentilesWithinBound(v, "uniform 1..100 ms");

  std::lognormal_distribution<double> lognormal(std::log(5.0), 1.0);  // median 5 ms
  for (double& x : v) x = lognormal(rng);
  ExpectPercentilesWithinBound(v, "lognormal, median 5 ms");

  std::exponential_distribution<double> exponential(1.0 / 2.0);  // mean 2 ms
  for (double& x : v) x = exponential(rng);
  ExpectPercentilesWithinBound(v, "exponential, mean 2 ms");

  // Every decade of the range, 1 us to 60 s, equally likely.
  std::uniform_real_distribution<double> log_uniform(std::log(H::kMinMs), std::log(H::kMaxMs));
  for (double& x : v) x = std::exp(log_uniform(rng));
  ExpectPercentilesWithinBound(v, "log-uniform 1 us..60 s");

  // A control loop's: most answers near 2 ms, a tail of slow ones, a few at the deadline.
  std::normal_distribution<double> normal(2.0, 0.3);
  for (int i = 0; i < n; ++i) {
    v[i] = i % 100 == 0 ? 40.0 : i % 10 == 0 ? 8.0 + (i % 7) : std::max(0.0, normal(rng));
  }
  ExpectPercentilesWithinBound(v, "bimodal control loop");
}

TEST(LatencyHistogramTest, MemoryIsConstantInTheNumberOfSamples) {
  // Inline buckets only: nothing on the heap that could grow, a fixed size, copyable as bytes.
  static_assert(std::is_trivially_copyable_v<H>);
  static_assert(sizeof(H) == sizeof(int64_t) * (H::kLogBuckets + 3) + 3 * sizeof(double));
  static_assert(sizeof(H) < 8 * 1024);

  // 10 million samples: 1 us, 2 us, ..., 10 s, whose nearest-rank percentiles are known exactly.
  const int64_t n = 10'000'000;
  H h;
  const H empty;
  for (int64_t i = 1; i <= n; ++i) h.Record(static_cast<double>(i) * 1e-3);
  EXPECT_EQ(sizeof(h), sizeof(empty));
  EXPECT_EQ(h.count(), n);
  EXPECT_EQ(h.min_ms(), 1e-3);
  EXPECT_EQ(h.max_ms(), 1e4);
  const double mean = (static_cast<double>(n) + 1.0) / 2.0 * 1e-3;
  EXPECT_NEAR(h.mean_ms(), mean, mean * 1e-6);
  for (double p : {1e-5, 0.001, 1.0, 10.0, 50.0, 90.0, 99.0, 99.9, 99.999, 100.0}) {
    const double rank = std::max(1.0, std::ceil(p / 100.0 * static_cast<double>(n)));
    const double exact = rank * 1e-3;
    EXPECT_NEAR(h.Percentile(p), exact, Allowed(exact)) << "p" << p;
  }
}

}  // namespace
}  // namespace mirage::robot_bridge
