#include "robot_bridge/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace mirage::robot_bridge {
namespace {

using Edges = std::array<double, LatencyHistogram::kLogBuckets + 1>;

// The log buckets' edges, kMinMs .. kMaxMs: log bucket k (1-based) is [edges[k-1], edges[k]).
// One table for the process, built on first use (no heap).
const Edges& LogEdges() {
  static const Edges edges = [] {
    Edges e;
    const double step = std::log(LatencyHistogram::kMaxMs / LatencyHistogram::kMinMs) /
                        LatencyHistogram::kLogBuckets;
    for (int k = 0; k <= LatencyHistogram::kLogBuckets; ++k) {
      e[k] = LatencyHistogram::kMinMs * std::exp(step * k);
    }
    e.front() = LatencyHistogram::kMinMs;
    e.back() = LatencyHistogram::kMaxMs;
    return e;
  }();
  return edges;
}

}  // namespace

int LatencyHistogram::BucketOf(double ms) {
  if (!(ms >= kMinMs)) return 0;  // NaN too (Record drops it before)
  if (ms >= kMaxMs) return kLogBuckets + 1;
  const Edges& e = LogEdges();
  // The first edge above 'ms' is the upper edge of its bucket: index 1..kLogBuckets.
  return static_cast<int>(std::upper_bound(e.begin(), e.end(), ms) - e.begin());
}

double LatencyHistogram::BucketLowerMs(int b) {
  if (b <= 0) return 0.0;
  if (b > kLogBuckets) return kMaxMs;
  return LogEdges()[b - 1];
}

void LatencyHistogram::Record(double ms) {
  if (std::isnan(ms)) return;
  ms = std::max(ms, 0.0);
  ++counts_[BucketOf(ms)];
  ++count_;
  sum_ms_ += ms;
  min_ms_ = std::min(min_ms_, ms);
  max_ms_ = std::max(max_ms_, ms);
}

double LatencyHistogram::Percentile(double p) const {
  if (count_ == 0) return 0.0;
  const double n = static_cast<double>(count_);
  // Nearest rank, 1..count_ (the comparisons also send a NaN 'p' to the smallest rank).
  int64_t rank = 1;
  if (p >= 100.0) {
    rank = count_;
  } else if (p > 0.0) {
    rank = std::clamp<int64_t>(static_cast<int64_t>(std::ceil(p / 100.0 * n)), 1, count_);
  }
  if (rank == 1) return min_ms_;
  if (rank == count_) return max_ms_;
  int b = 0;
  int64_t seen = counts_[0];
  while (seen < rank) seen += counts_[++b];
  // The rank-th value lies in bucket b and in [min, max]: the bucket's geometric middle (the
  // smallest worst-case relative error) clamped into [min, max] keeps it within the bound.
  double estimate;
  if (b == 0) {
    estimate = kMinMs / 2;
  } else if (b > kLogBuckets) {
    estimate = max_ms_;
  } else {
    estimate = std::sqrt(BucketLowerMs(b) * BucketLowerMs(b + 1));
  }
  return std::clamp(estimate, min_ms_, max_ms_);
}

}  // namespace mirage::robot_bridge
