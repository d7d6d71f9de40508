#ifndef MIRAGE_SERVER_METRICS_SERVER_METRICS_H_
#define MIRAGE_SERVER_METRICS_SERVER_METRICS_H_

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "core/common/status_codes.h"
#include "server/metrics/metrics_registry.h"

namespace mirage::server::metrics {

// The policy label a request is counted under: "" for calls without a policy, "_unknown" for a
// name the server does not serve (so a client cannot grow the number of series).
inline constexpr char kUnknownPolicyLabel[] = "_unknown";

// One model the server serves, for mirage_model_info.
struct ModelInfo {
  std::string policy;   // the name clients ask for, e.g. "hlsd-1.0-safety"
  std::string kind;     // "lfh", "hlsd" or "dwa"
  std::string version;  // model version, or "builtin"
};

// The planning server's metric families, registered in a MetricsRegistry:
//   mirage_requests_total{method,policy,code}          RPCs finished, by gRPC status
//   mirage_request_duration_seconds{method,policy}     RPC latency at the server (histogram)
//   mirage_planner_compute_seconds{policy}             time in core::Planner::Plan per cycle
//   mirage_in_flight_requests{method}                  RPCs started and not finished
//   mirage_streams_active                              open streaming RPCs (PlanStream)
//   mirage_model_info{policy,kind,version} 1           the models served (replaced on reload)
//   mirage_reloads_total{result}                       model reloads, "success" or "failure"
//   mirage_build_info{version} 1
// 'method' is the full gRPC method ("/mirage.v1.Planner/Plan"); callers must pass a bounded set.
// Policies are normalised against the served models (SetModels). Everything is thread-safe; the
// per-call work is a few hash lookups under reader locks plus atomic adds.
class ServerMetrics {
 public:
  // Histogram bounds for latencies: 1, 2.5, 5 x 10^e seconds from 10 us to 1 s.
  static std::vector<double> LatencyBuckets();

  // Registers the families in 'registry', which must outlive this object.
  ServerMetrics(MetricsRegistry* registry, absl::string_view build_version);
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // The counters and latency histogram of one (method, policy label): look it up once per call
  // (or keep it) and Record() the outcome. Stable for the life of the ServerMetrics.
  class RequestSeries {
   public:
    // One finished call: its gRPC status code and its server-side latency in seconds.
    void Record(int code, double seconds);

   private:
    friend class ServerMetrics;
    RequestSeries(CounterFamily* requests, Histogram* duration, std::string method,
                  std::string policy);

    CounterFamily* requests_;
    Histogram* duration_;
    std::string method_;
    std::string policy_;
    std::array<std::atomic<Counter*>, common::kStatusCodeCount>
        by_code_{};  // found on first use of each code
  };
  // 'policy' as the request named it ("" when the method has none); it is normalised here.
  RequestSeries& ForRequest(absl::string_view method, absl::string_view policy)
      ABSL_LOCKS_EXCLUDED(mutex_);

  // Shorthand for ForRequest(method, policy).Record(code, seconds).
  void RecordRequest(absl::string_view method, absl::string_view policy, int code, double seconds) {
    ForRequest(method, policy).Record(code, seconds);
  }
  // One planning cycle's time in the planner (PlanResponse.compute_us / 1e6). Not needed when the
  // metrics interceptor is installed: it records this from each PlanResponse.
  void RecordPlannerCompute(absl::string_view policy, double seconds) ABSL_LOCKS_EXCLUDED(mutex_);

  // Increment when a call starts, Decrement when it ends (the interceptor does both).
  Gauge& InFlight(absl::string_view method) { return in_flight_->WithLabels({method}); }
  Gauge& streams_active() { return *streams_active_; }

  // The served models: replaces every mirage_model_info series at once and the set of policy
  // names counted under their own label. Call at start-up and after each successful reload.
  void SetModels(const std::vector<ModelInfo>& models) ABSL_LOCKS_EXCLUDED(mutex_);
  // A reload attempt's outcome (mirage_reloads_total{result="success"|"failure"}).
  void RecordReload(bool success);

  // The label 'policy' is counted under: itself when served, "" when empty, else "_unknown".
  std::string PolicyLabel(absl::string_view policy) const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  // The caller holds mutex_ (shared or exclusive).
  absl::string_view PolicyLabelLocked(absl::string_view policy) const
      ABSL_SHARED_LOCKS_REQUIRED(mutex_);

  CounterFamily* requests_;
  HistogramFamily* duration_;
  HistogramFamily* compute_;
  GaugeFamily* in_flight_;
  Gauge* streams_active_;
  GaugeFamily* model_info_;
  Counter* reload_success_;
  Counter* reload_failure_;

  // (method, policy label) keys, found by a pair of string_views without allocating.
  using Key = std::pair<absl::string_view, absl::string_view>;
  struct KeyHash {
    using is_transparent = void;
    size_t operator()(Key key) const;
  };
  struct KeyEq {
    using is_transparent = void;
    bool operator()(Key a, Key b) const { return a == b; }
  };

  mutable absl::Mutex mutex_;  // shared: lookups; exclusive: inserts, SetModels
  absl::flat_hash_set<std::string> policies_ ABSL_GUARDED_BY(mutex_);
  absl::flat_hash_map<std::pair<std::string, std::string>, std::unique_ptr<RequestSeries>, KeyHash,
                      KeyEq>
      series_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace mirage::server::metrics

#endif  // MIRAGE_SERVER_METRICS_SERVER_METRICS_H_
