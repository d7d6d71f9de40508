#ifndef MIRAGE_ROBOT_BRIDGE_LATENCY_HISTOGRAM_H_
#define MIRAGE_ROBOT_BRIDGE_LATENCY_HISTOGRAM_H_

#include <array>
#include <cstdint>
#include <limits>

namespace mirage::robot_bridge {

// Durations in milliseconds (the bridge's request round trips) counted into fixed log-spaced
// buckets, so that a run of any length keeps percentiles in constant memory (about 7 KiB, inline,
// no heap; Record() never allocates). The buckets: [0, 1 us); kLogBuckets buckets from 1 us to
// 60 s, each about 1.02 times as wide as the one below; [60 s, +inf).
//
// Precision of Percentile(): for a true percentile from 1 us to 60 s, within kRelativeError (1 %)
// of the exact nearest-rank value; below 1 us, within 1 us; beyond 60 s, the largest value
// recorded (an upper bound). The smallest and largest ranks (p -> 0, p = 100, a single sample)
// are exact, as are count(), min_ms() and max_ms(); sum_ms() is a double sum.
class LatencyHistogram {
 public:
  static constexpr double kMinMs = 1e-3;   // 1 us: the lower edge of the first log bucket
  static constexpr double kMaxMs = 6e4;    // 60 s: the upper edge of the last log bucket
  static constexpr int kLogBuckets = 905;  // (kMaxMs / kMinMs)^(1 / 905) = 1.01999 per bucket
  static constexpr double kRelativeError = 0.01;  // sqrt(growth) - 1 = 0.0099 < 1 %

  // One duration (ms). A negative one counts as 0; NaN is ignored; +inf counts beyond 60 s.
  void Record(double ms);

  // The 'p'-th percentile (nearest rank, p in (0, 100]; smaller p gives the smallest value,
  // larger the largest) in ms, to the precision above; 0 before any sample.
  double Percentile(double p) const;

  int64_t count() const { return count_; }
  double sum_ms() const { return sum_ms_; }
  double mean_ms() const { return count_ > 0 ? sum_ms_ / static_cast<double>(count_) : 0.0; }
  double min_ms() const { return count_ > 0 ? min_ms_ : 0.0; }  // 0 before any sample
  double max_ms() const { return count_ > 0 ? max_ms_ : 0.0; }

  // The bucket 'ms' falls in: 0 below 1 us, 1..kLogBuckets, kLogBuckets + 1 from 60 s on.
  static int BucketOf(double ms);
  // Bucket 'b''s lower edge (ms): 0 for bucket 0, kMinMs for bucket 1, kMaxMs for the last.
  static double BucketLowerMs(int b);

 private:
  std::array<int64_t, kLogBuckets + 2> counts_{};  // per bucket, not cumulative
  int64_t count_ = 0;
  double sum_ms_ = 0.0;
  double min_ms_ = std::numeric_limits<double>::infinity();
  double max_ms_ = 0.0;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_LATENCY_HISTOGRAM_H_
