// Costs of the server's metrics: recording on the hot path, a scrape's rendering, and the gRPC
// interceptor's overhead per RPC (the same in-process unary call with and without it).
#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>
#include <sys/resource.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "server/metrics/metrics_interceptor.h"
#include "server/metrics/metrics_registry.h"
#include "server/metrics/server_metrics.h"

namespace {

namespace metrics = mirage::server::metrics;

void BM_CounterIncrement(benchmark::State& state) {
  static metrics::MetricsRegistry* registry = new metrics::MetricsRegistry;
  static metrics::Counter* counter = &registry->AddCounter("c_total", "c").Get();
  for (auto _ : state) counter->Increment();
  benchmark::DoNotOptimize(counter->Value());
}
BENCHMARK(BM_CounterIncrement)->Threads(1)->Threads(2);  // 2 threads: one shared counter

void BM_GaugeAdd(benchmark::State& state) {
  metrics::MetricsRegistry registry;
  metrics::Gauge& gauge = registry.AddGauge("g", "g").Get();
  for (auto _ : state) gauge.Increment();
  benchmark::DoNotOptimize(gauge.Value());
}
BENCHMARK(BM_GaugeAdd);

void BM_HistogramObserve(benchmark::State& state) {
  metrics::MetricsRegistry registry;
  metrics::Histogram& h =
      registry.AddHistogram("h", "h", {}, metrics::ServerMetrics::LatencyBuckets()).Get();
  double v = 1e-6;
  for (auto _ : state) {
    h.Observe(v);
    v = v < 2.0 ? v * 1.37 : 1e-6;  // walk every bucket
  }
  benchmark::DoNotOptimize(h.Collect().count);
}
BENCHMARK(BM_HistogramObserve);

void BM_FamilyLookup(benchmark::State& state) {
  metrics::MetricsRegistry registry;
  metrics::CounterFamily& f = registry.AddCounter("r_total", "r", {"method", "policy", "code"});
  f.WithLabels({"/mirage.v1.Planner/Plan", "hlsd-1.0-safety", "OK"});
  for (auto _ : state) {
    f.WithLabels({"/mirage.v1.Planner/Plan", "hlsd-1.0-safety", "OK"}).Increment();
  }
}
BENCHMARK(BM_FamilyLookup);

// What the interceptor does per finished call (policy normalisation, two lookups, two records).
void BM_RecordRequest(benchmark::State& state) {
  metrics::MetricsRegistry registry;
  metrics::ServerMetrics m(&registry, "bench");
  m.SetModels({{"hlsd-1.0-safety", "hlsd", "1"}, {"dwa", "dwa", "builtin"}});
  for (auto _ : state) {
    m.RecordRequest("/mirage.v1.Planner/Plan", "hlsd-1.0-safety", 0, 1.5e-4);
    m.RecordPlannerCompute("hlsd-1.0-safety", 1e-4);
  }
}
BENCHMARK(BM_RecordRequest);

// A scrape of ~50 series: 40 counters and 10 latency histograms (16 buckets each).
void BM_Render50Series(benchmark::State& state) {
  metrics::MetricsRegistry registry;
  metrics::ServerMetrics m(&registry, "bench");
  std::vector<metrics::ModelInfo> models;
  for (int p = 0; p < 5; ++p) models.push_back({absl::StrCat("policy-", p), "hlsd", "1"});
  m.SetModels(models);
  for (int p = 0; p < 5; ++p) {
    for (int code : {0, 3, 5, 4}) {
      for (const char* method : {"/mirage.v1.Planner/Plan", "/mirage.v1.Planner/PlanStream"}) {
        m.RecordRequest(method, models[static_cast<size_t>(p)].policy, code, 2e-4);
      }
    }
  }
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = registry.Render();
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_Render50Series);

class TrivialPlanner final : public mirage::v1::Planner::Service {
 public:
  explicit TrivialPlanner(bool check_cancelled) : check_cancelled_(check_cancelled) {}
  grpc::Status Plan(grpc::ServerContext* context, const mirage::v1::PlanRequest*,
                    mirage::v1::PlanResponse* response) override {
    if (check_cancelled_ && context->IsCancelled()) return grpc::Status::CANCELLED;
    response->set_compute_us(100.0);
    return grpc::Status::OK;
  }

 private:
  const bool check_cancelled_;
};

// An interceptor that only proceeds: what gRPC's interception machinery costs by itself.
class NoOpInterceptor final : public grpc::experimental::Interceptor {
 public:
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    methods->Proceed();
  }
};
class NoOpFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo*) override {
    return new NoOpInterceptor;
  }
};

double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// One unary Plan over loopback TCP; arg 0: no interceptor, 1: the metrics interceptor, 2: a no-op
// interceptor, 3: no interceptor but the handler asks ServerContext::IsCancelled() (as
// PlannerService does). 'process_cpu_us' is the whole process' CPU (client and server threads) per
// call: the differences between the runs are the interceptors' costs.
void BM_UnaryPlanRpc(benchmark::State& state) {
  metrics::MetricsRegistry registry;
  metrics::ServerMetrics m(&registry, "bench");
  m.SetModels({{"dwa", "dwa", "builtin"}});
  TrivialPlanner service(state.range(0) == 3);
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  if (state.range(0) != 0) {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> c;
    if (state.range(0) == 1) c.push_back(metrics::MakeMetricsInterceptorFactory(&m));
    if (state.range(0) == 2) c.push_back(std::make_unique<NoOpFactory>());
    builder.experimental().SetInterceptorCreators(std::move(c));
  }
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  auto stub = mirage::v1::Planner::NewStub(
      grpc::CreateChannel(absl::StrCat("127.0.0.1:", port), grpc::InsecureChannelCredentials()));
  mirage::v1::PlanRequest request;
  request.set_policy("dwa");
  request.mutable_scan()->mutable_ranges()->Resize(720, 5.0f);
  for (int i = 0; i < 200; ++i) {  // warm up: connection, threads
    grpc::ClientContext context;
    mirage::v1::PlanResponse response;
    (void)stub->Plan(&context, request, &response);
  }
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    grpc::ClientContext context;
    mirage::v1::PlanResponse response;
    if (!stub->Plan(&context, request, &response).ok()) state.SkipWithError("RPC failed");
  }
  const double cpu = ProcessCpuSeconds() - cpu0;
  state.counters["process_cpu_us"] = 1e6 * cpu / static_cast<double>(state.iterations());
  server->Shutdown();
}
BENCHMARK(BM_UnaryPlanRpc)
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (int round = 0; round < 6; ++round) b->Arg(0)->Arg(2)->Arg(1)->Arg(3);  // interleaved
    })
    ->UseRealTime()
    ->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
