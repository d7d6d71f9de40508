#ifndef MIRAGE_SERVER_METRICS_METRICS_REGISTRY_H_
#define MIRAGE_SERVER_METRICS_METRICS_REGISTRY_H_

#include <atomic>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"

namespace mirage::server::metrics {

// The Content-Type of MetricsRegistry::Render()'s output (Prometheus text format 0.0.4).
inline constexpr char kTextFormatContentType[] = "text/plain; version=0.0.4; charset=utf-8";

// A monotonically increasing integer (requests, reloads). Lock-free: one relaxed atomic add.
class Counter {
 public:
  void Increment(uint64_t n = 1) { value_.fetch_add(n, std::memory_order_relaxed); }
  uint64_t Value() const { return value_.load(std::memory_order_relaxed); }

 private:
  alignas(64) std::atomic<uint64_t> value_{0};  // own cache line: no false sharing
};

// A value that goes up and down (in-flight requests, info series set to 1). Lock-free.
class Gauge {
 public:
  void Set(double value) { value_.store(value, std::memory_order_relaxed); }
  void Add(double delta);
  void Increment() { Add(1.0); }
  void Decrement() { Add(-1.0); }
  double Value() const { return value_.load(std::memory_order_relaxed); }

 private:
  alignas(64) std::atomic<double> value_{0.0};
};

// Observations counted into fixed buckets (upper bounds, inclusive: v <= le) plus their sum.
// Observe() is a binary search, one atomic add and one compare-exchange loop on the sum. A
// scrape concurrent with Observe() may see a sum one observation ahead of or behind the counts.
class Histogram {
 public:
  // 'bounds': strictly increasing, finite; kept by the family, which outlives the histogram.
  explicit Histogram(const std::vector<double>* bounds);

  // NaN is counted in the +Inf bucket only (and makes the sum NaN, as Prometheus clients do).
  void Observe(double value);

  struct Snapshot {
    std::vector<uint64_t> cumulative;  // one per bound, then +Inf (== count)
    uint64_t count = 0;
    double sum = 0.0;
  };
  Snapshot Collect() const;
  const std::vector<double>& bounds() const { return *bounds_; }

 private:
  const std::vector<double>* bounds_;
  std::unique_ptr<std::atomic<uint64_t>[]> counts_;  // per bucket, not cumulative; last: +Inf
  alignas(64) std::atomic<double> sum_{0.0};
};

enum class MetricType { kCounter, kGauge, kHistogram };

// What every family has: a name, help text, fixed label names, and its exposition.
class FamilyBase {
 public:
  virtual ~FamilyBase() = default;
  const std::string& name() const { return name_; }
  const std::string& help() const { return help_; }
  MetricType type() const { return type_; }
  const std::vector<std::string>& label_names() const { return label_names_; }

  // Appends HELP, TYPE and every series (sorted by label values) in text format 0.0.4.
  virtual void Render(std::string* out) const = 0;

 protected:
  FamilyBase(std::string name, std::string help, MetricType type,
             std::vector<std::string> label_names);

  // Checks the value count of a lookup; a mismatch is a programmer error and aborts.
  void CheckArity(size_t values) const;
  // 'a="x",b="y"' for 'values', escaped; empty for no labels.
  std::string RenderLabelPairs(absl::Span<const absl::string_view> values) const;

 private:
  std::string name_;
  std::string help_;
  MetricType type_;
  std::vector<std::string> label_names_;
};

// Allocation-free lookup of a label-value tuple (std::vector<std::string> keys, found by a span
// of string_views).
struct LabelValuesHash {
  using is_transparent = void;
  size_t operator()(absl::Span<const absl::string_view> values) const;
  size_t operator()(const std::vector<std::string>& values) const;
};
struct LabelValuesEq {
  using is_transparent = void;
  template <typename A, typename B>
  bool operator()(const A& a, const B& b) const {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (absl::string_view(a[i]) != absl::string_view(b[i])) return false;
    }
    return true;
  }
};

template <typename T>
class Family;
// Every child of a gauge family replaced at once by 'series' (label values, value), so that a
// scrape sees either the old set or the new one (info series such as the models after a reload).
// References to the old children dangle from here on.
void ReplaceAll(Family<Gauge>* family,
                const std::vector<std::pair<std::vector<std::string>, double>>& series);

// The series of one metric, one child per distinct tuple of label values (one value per label
// name, in order). Lookups take a reader lock and hash the values (no allocation once the child
// exists): look a child up once and keep the reference on hot paths. References stay valid until
// the child is removed (Remove, Clear, ReplaceAll) or the registry is destroyed.
template <typename T>
class Family final : public FamilyBase {
 public:
  Family(std::string name, std::string help, MetricType type, std::vector<std::string> label_names,
         std::vector<double> bounds);

  // The child for 'values', created (at zero) on first use. Wrong arity aborts.
  T& WithLabels(absl::Span<const absl::string_view> values) ABSL_LOCKS_EXCLUDED(mutex_);
  T& WithLabels(std::initializer_list<absl::string_view> values) {
    return WithLabels(absl::MakeConstSpan(values.begin(), values.size()));
  }
  // The single child of a family without labels.
  T& Get() { return WithLabels(absl::Span<const absl::string_view>()); }

  // Drops one child / every child; references to them dangle from here on.
  void Remove(absl::Span<const absl::string_view> values) ABSL_LOCKS_EXCLUDED(mutex_);
  void Clear() ABSL_LOCKS_EXCLUDED(mutex_);
  size_t size() const ABSL_LOCKS_EXCLUDED(mutex_);

  void Render(std::string* out) const override ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  friend void ReplaceAll(Family<Gauge>* family,
                         const std::vector<std::pair<std::vector<std::string>, double>>& series);
  std::unique_ptr<T> NewChild() const;
  void RenderChild(const std::string& pairs, const T& child, std::string* out) const;

  struct Child {
    std::string label_pairs;  // pre-rendered 'a="x",b="y"'
    std::unique_ptr<T> metric;
  };

  const std::vector<double> bounds_;  // histograms only
  mutable absl::Mutex mutex_;         // readers: lookups and rendering
  using ChildMap =
      absl::flat_hash_map<std::vector<std::string>, Child, LabelValuesHash, LabelValuesEq>;
  ChildMap children_ ABSL_GUARDED_BY(mutex_);
};

extern template class Family<Counter>;
extern template class Family<Gauge>;
extern template class Family<Histogram>;
using CounterFamily = Family<Counter>;
using GaugeFamily = Family<Gauge>;
using HistogramFamily = Family<Histogram>;

// A set of metric families and their exposition. Families are registered at start-up (a name
// must match [a-zA-Z_:][a-zA-Z0-9_:]*, label names [a-zA-Z_][a-zA-Z0-9_]* and not start with
// "__"; histograms may not use "le"; a duplicate name or a bad name aborts: programmer errors)
// and live as long as the registry. Everything is thread-safe.
class MetricsRegistry {
 public:
  MetricsRegistry() = default;
  MetricsRegistry(const MetricsRegistry&) = delete;
  MetricsRegistry& operator=(const MetricsRegistry&) = delete;

  CounterFamily& AddCounter(std::string name, std::string help,
                            std::vector<std::string> label_names = {});
  GaugeFamily& AddGauge(std::string name, std::string help,
                        std::vector<std::string> label_names = {});
  // 'bounds': strictly increasing finite upper bounds (the +Inf bucket is implicit).
  HistogramFamily& AddHistogram(std::string name, std::string help,
                                std::vector<std::string> label_names, std::vector<double> bounds);

  // Every family in registration order, in the text exposition format 0.0.4.
  std::string Render() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  void Register(std::unique_ptr<FamilyBase> family) ABSL_LOCKS_EXCLUDED(mutex_);

  mutable absl::Mutex mutex_;  // readers: lookups and rendering
  std::vector<std::unique_ptr<FamilyBase>> families_ ABSL_GUARDED_BY(mutex_);
};

// 'count' bounds start, start*factor, ... (start > 0, factor > 1).
std::vector<double> ExponentialBuckets(double start, double factor, int count);
// 1, 2.5 and 5 x 10^e for e in [lowest_exponent, highest_exponent), then 10^highest_exponent;
// each bound is the double nearest its decimal value ((-5, 0): 1e-05, 2.5e-05, ..., 0.5, 1).
std::vector<double> DecadeBuckets(int lowest_exponent, int highest_exponent);

// A sample value as Prometheus' Go client writes it (strconv 'g', shortest round trip: "1e-05",
// "0.25", "1e+06", "+Inf", "-Inf", "NaN").
std::string FormatValue(double value);
// Label value escaping of the text format: backslash, double quote and newline.
std::string EscapeLabelValue(absl::string_view value);
// HELP text escaping: backslash and newline.
std::string EscapeHelp(absl::string_view help);

}  // namespace mirage::server::metrics

#endif  // MIRAGE_SERVER_METRICS_METRICS_REGISTRY_H_
