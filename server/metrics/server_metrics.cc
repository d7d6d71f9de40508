#include "server/metrics/server_metrics.h"

#include "absl/hash/hash.h"
#include "core/common/status_codes.h"

namespace mirage::server::metrics {

std::vector<double> ServerMetrics::LatencyBuckets() { return DecadeBuckets(-5, 0); }

ServerMetrics::ServerMetrics(MetricsRegistry* registry, absl::string_view build_version) {
  requests_ = &registry->AddCounter("mirage_requests_total",
                                    "RPCs finished by the planning server, by method, policy and "
                                    "gRPC status code.",
                                    {"method", "policy", "code"});
  duration_ = &registry->AddHistogram(
      "mirage_request_duration_seconds",
      "Server-side RPC latency in seconds, from the call reaching a server thread to its status "
      "being sent (a whole stream for PlanStream).",
      {"method", "policy"}, LatencyBuckets());
  compute_ = &registry->AddHistogram("mirage_planner_compute_seconds",
                                     "Time in the planner per planning cycle, in seconds.",
                                     {"policy"}, LatencyBuckets());
  in_flight_ = &registry->AddGauge("mirage_in_flight_requests",
                                   "RPCs started and not yet finished.", {"method"});
  streams_active_ =
      &registry->AddGauge("mirage_streams_active", "Streaming RPCs (PlanStream) open now.").Get();
  model_info_ = &registry->AddGauge("mirage_model_info",
                                    "The policies this server serves (1 per policy), with the "
                                    "planner kind and model version.",
                                    {"policy", "kind", "version"});
  CounterFamily& reloads = registry->AddCounter(
      "mirage_reloads_total", "Model reloads by outcome (success or failure).", {"result"});
  reload_success_ = &reloads.WithLabels({"success"});
  reload_failure_ = &reloads.WithLabels({"failure"});
  registry
      ->AddGauge("mirage_build_info", "The Mirage release this server is (always 1).", {"version"})
      .WithLabels({build_version})
      .Set(1.0);
}

ServerMetrics::RequestSeries::RequestSeries(CounterFamily* requests, Histogram* duration,
                                            std::string method, std::string policy)
    : requests_(requests),
      duration_(duration),
      method_(std::move(method)),
      policy_(std::move(policy)) {}

void ServerMetrics::RequestSeries::Record(int code, double seconds) {
  const size_t index = static_cast<size_t>(common::NormalisedStatusCode(code));
  Counter* counter = by_code_[index].load(std::memory_order_acquire);
  if (counter == nullptr) {
    // Two threads may both look it up; the family returns the same child to both.
    counter =
        &requests_->WithLabels({method_, policy_, common::StatusCodeName(static_cast<int>(index))});
    by_code_[index].store(counter, std::memory_order_release);
  }
  counter->Increment();
  duration_->Observe(seconds);
}

size_t ServerMetrics::KeyHash::operator()(Key key) const {
  return absl::Hash<absl::string_view>()(key.first) * 1000003u ^
         absl::Hash<absl::string_view>()(key.second);
}

absl::string_view ServerMetrics::PolicyLabelLocked(absl::string_view policy) const {
  if (policy.empty()) return "";
  auto it = policies_.find(policy);
  return it != policies_.end() ? absl::string_view(*it) : absl::string_view(kUnknownPolicyLabel);
}

std::string ServerMetrics::PolicyLabel(absl::string_view policy) const {
  absl::ReaderMutexLock lock(&mutex_);
  return std::string(PolicyLabelLocked(policy));
}

ServerMetrics::RequestSeries& ServerMetrics::ForRequest(absl::string_view method,
                                                        absl::string_view policy) {
  {
    absl::ReaderMutexLock lock(&mutex_);
    auto it = series_.find(Key(method, PolicyLabelLocked(policy)));
    if (it != series_.end()) return *it->second;
  }
  absl::MutexLock lock(&mutex_);
  const absl::string_view label = PolicyLabelLocked(policy);
  auto it = series_.find(Key(method, label));
  if (it != series_.end()) return *it->second;
  Histogram& duration = duration_->WithLabels({method, label});
  std::unique_ptr<RequestSeries> series(
      new RequestSeries(requests_, &duration, std::string(method), std::string(label)));
  RequestSeries& ref = *series;
  series_.emplace(std::make_pair(std::string(method), std::string(label)), std::move(series));
  return ref;
}

void ServerMetrics::RecordPlannerCompute(absl::string_view policy, double seconds) {
  Histogram* histogram = nullptr;
  {
    absl::ReaderMutexLock lock(&mutex_);
    histogram = &compute_->WithLabels({PolicyLabelLocked(policy)});
  }
  histogram->Observe(seconds);
}

void ServerMetrics::SetModels(const std::vector<ModelInfo>& models) {
  std::vector<std::pair<std::vector<std::string>, double>> series;
  absl::flat_hash_set<std::string> policies;
  for (const ModelInfo& m : models) {
    series.push_back({{m.policy, m.kind, m.version}, 1.0});
    policies.insert(m.policy);
  }
  ReplaceAll(model_info_, series);
  absl::MutexLock lock(&mutex_);
  policies_.swap(policies);
}

void ServerMetrics::RecordReload(bool success) {
  (success ? reload_success_ : reload_failure_)->Increment();
}

}  // namespace mirage::server::metrics
