// `mirage bench`: a load generator for a planning server (ghz-style report).
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/commands/bench_load.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/server_options.h"
#include "client/service/channel.h"
#include "core/common/percentile.h"
#include "core/common/status_codes.h"
#include "core/geometry/lidar_spec.h"
#include "core/planning/planner.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "proto/convert/plan_request.h"

namespace mirage::client {
namespace {

struct BenchOptions {
  ChannelOptions server;
  std::string policy = "hlsd-1.0";
  int concurrency = 1;
  int connections = 1;
  int64_t count = 0;          // 0: run for 'duration'
  double duration = 10.0;     // s
  std::string rpc = "plan";   // "plan" or "check" (grpc.health.v1.Health/Check)
  bool policy_given = false;  // -p on the command line: a Check names that policy
  bool stream = false;
  double timeout = 1.0;  // per request, s
  bool json = false;
};

// An open-field 720-beam request with a cylinder ahead: the typical work of one cycle.
v1::PlanRequest BenchRequest(const std::string& policy) {
  planning::PlanInput in;
  in.scan.layout = geometry::LidarSpec::Ust10lx(30.0);
  for (int i = 0; i < in.scan.layout.beams; ++i) {
    const double a = std::abs(in.scan.layout.BeamAngle(i));
    in.scan.ranges.push_back(a < 0.1 ? 1.5f : a < 1.2 ? 4.0f : 2.0f);
  }
  in.goal = {5.0, 0.5};
  in.velocity = {0.5, 0.0};
  v1::PlanRequest r;
  proto_convert::ToPlanRequest(policy, in, &r);
  return r;
}

absl::string_view CodeName(grpc::StatusCode c) {
  return common::StatusCodeName(static_cast<int>(c));
}

// Opens 'o.connections' channels (distinct channel ids: distinct connections) and a stub of
// 'Service' on each; MakeChannel's error when a channel cannot be made.
template <typename Service>
absl::Status MakeStubs(const BenchOptions& o,
                       std::vector<std::unique_ptr<typename Service::Stub>>* stubs) {
  for (int k = 0; k < o.connections; ++k) {
    absl::StatusOr<std::unique_ptr<typename Service::Stub>> stub =
        MakeStub<Service>(o.server, k + 1);
    if (!stub.ok()) return stub.status();
    stubs->push_back(*std::move(stub));
  }
  return absl::OkStatus();
}

template <typename Stub>
std::vector<Stub*> Pointers(const std::vector<std::unique_ptr<Stub>>& stubs) {
  std::vector<Stub*> out;
  for (const auto& stub : stubs) out.push_back(stub.get());
  return out;
}

// The service a Check names: the whole server (""), or the policy given with -p; for Plan, the
// policy.
std::string BenchService(const BenchOptions& o) {
  if (o.rpc != "check") return o.policy;
  return o.policy_given ? o.policy : "";
}

// Runs the load 'o' describes against 'service'; MakeChannel's error when a channel cannot be
// made.
absl::StatusOr<LoadResult> SendLoad(const BenchOptions& o, const std::string& service) {
  LoadSpec spec;
  spec.concurrency = o.concurrency;
  spec.count = o.count;
  spec.duration_s = o.duration;
  spec.stream = o.stream;
  spec.timeout_s = o.timeout;
  if (o.rpc == "check") {
    std::vector<std::unique_ptr<grpc::health::v1::Health::Stub>> stubs;
    if (absl::Status s = MakeStubs<grpc::health::v1::Health>(o, &stubs); !s.ok()) return s;
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(service);
    return RunLoad(spec, Pointers(stubs), request);
  }
  std::vector<std::unique_ptr<v1::Planner::Stub>> stubs;
  if (absl::Status s = MakeStubs<v1::Planner>(o, &stubs); !s.ok()) return s;
  return RunLoad(spec, Pointers(stubs), BenchRequest(o.policy));
}

// The report's figures of a load run, but for the percentiles.
struct BenchFigures {
  int64_t count = 0;  // requests sent: every status code, and the answers not SERVING
  double min_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
  double qps = 0.0;  // successful requests per second
};

BenchFigures Figures(const LoadResult& result) {
  const std::vector<double>& all = result.latency_us;
  BenchFigures f;
  f.count = result.not_serving;
  for (const auto& [c, n] : result.codes) f.count += n;
  const auto [lo, hi] = std::minmax_element(all.begin(), all.end());
  f.min_us = all.empty() ? 0.0 : *lo;
  f.max_us = all.empty() ? 0.0 : *hi;
  for (double v : all) f.mean_us += v;
  f.mean_us = all.empty() ? 0.0 : f.mean_us / static_cast<double>(all.size());
  f.qps = static_cast<double>(all.size()) / result.total_s;
  return f;
}

// One JSON object. Reorders 'result->latency_us' (the percentiles).
void PrintJsonReport(const BenchOptions& o, const std::string& service, LoadResult* result,
                     const BenchFigures& f) {
  std::string code_json;
  for (const auto& [c, n] : result->codes) {
    code_json += absl::StrFormat("%s\"%s\": %d", code_json.empty() ? "" : ", ", CodeName(c), n);
  }
  if (result->not_serving > 0) {
    code_json += absl::StrFormat("%s\"NOT_SERVING\": %d", code_json.empty() ? "" : ", ",
                                 result->not_serving);
  }
  std::vector<double>* all = &result->latency_us;
  absl::PrintF(
      "{\"rpc\": \"%s\", \"policy\": \"%s\", \"mode\": \"%s\", \"concurrency\": %d, "
      "\"connections\": %d, \"count\": %d, \"ok\": %d, \"total_s\": %.3f, \"qps\": %.1f, "
      "\"mean_us\": %.1f, \"p50_us\": %.1f, \"p90_us\": %.1f, \"p99_us\": %.1f, "
      "\"max_us\": %.1f, \"codes\": {%s}}\n",
      o.rpc, service, o.stream ? "stream" : "unary", o.concurrency, o.connections, f.count,
      static_cast<int64_t>(all->size()), result->total_s, f.qps, f.mean_us,
      common::Percentile(all, 50), common::Percentile(all, 90), common::Percentile(all, 99),
      f.max_us, code_json);
}

// The ghz-style report: summary, latency distribution, status codes. Reorders
// 'result->latency_us' (the percentiles).
void PrintTextReport(const BenchOptions& o, const std::string& service, LoadResult* result,
                     const BenchFigures& f) {
  const std::string what =
      o.rpc == "check"
          ? (service.empty() ? "health Check of the server"
                             : absl::StrFormat("health Check of policy %s", service))
          : absl::StrFormat("%s, policy %s", o.stream ? "PlanStream" : "unary Plan", service);
  std::printf("Summary (%s, %d workers on %d connections):\n", what.c_str(), o.concurrency,
              o.connections);
  std::printf("  Count:        %lld\n", static_cast<long long>(f.count));
  std::printf("  Total:        %.2f s\n", result->total_s);
  std::printf("  Slowest:      %.1f us\n", f.max_us);
  std::printf("  Fastest:      %.1f us\n", f.min_us);
  std::printf("  Average:      %.1f us\n", f.mean_us);
  std::printf("  Requests/sec: %.1f\n\nLatency distribution:\n", f.qps);
  for (double p : {10.0, 25.0, 50.0, 75.0, 90.0, 95.0, 99.0, 99.9}) {
    std::printf("  %5.1f %% in %.1f us\n", p, common::Percentile(&result->latency_us, p));
  }
  std::printf("\nStatus code distribution:\n");
  for (const auto& [c, n] : result->codes) {
    std::printf("  [%s]  %lld responses\n", std::string(CodeName(c)).c_str(),
                static_cast<long long>(n));
  }
  if (result->not_serving > 0) {
    std::printf("  [OK, NOT_SERVING]  %lld responses\n",
                static_cast<long long>(result->not_serving));
  }
}

// Exits 0 when every request succeeded (and every Check answered SERVING), 1 otherwise, 2 for
// bad usage or a channel that cannot be made.
int RunBench(const BenchOptions& o) {
  if (o.rpc == "check" && o.stream) {
    std::fprintf(stderr,
                 "mirage bench: --stream is PlanStream's; the health Check is unary only "
                 "(compare PlanStream with unary Checks at the same -c and --connections)\n");
    return 2;
  }
  const std::string service = BenchService(o);
  absl::StatusOr<LoadResult> result = SendLoad(o, service);
  if (!result.ok()) return ReportError("bench", result.status(), 2);
  const BenchFigures figures = Figures(*result);
  if (o.json) {
    PrintJsonReport(o, service, &*result, figures);
  } else {
    PrintTextReport(o, service, &*result, figures);
  }
  const bool all_ok = result->not_serving == 0 && result->codes.size() == 1 &&
                      result->codes.count(grpc::StatusCode::OK) == 1;
  return all_ok ? 0 : 1;
}

}  // namespace

void RegisterBench(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "bench",
      "Load generator for a planning server: concurrent workers send Plan requests (unary, or\n"
      "one PlanStream session each) for a duration or a count, then report count, QPS,\n"
      "latency percentiles and the status codes (ghz-style). With --rpc check the same workers\n"
      "send the standard grpc.health.v1.Health/Check instead, a trivial call: gRPC's own floor\n"
      "on this machine, to read the Plan figures against. Exits 1 if any request failed (for a\n"
      "Check: any answer not SERVING too)");
  auto o = std::make_shared<BenchOptions>();
  AddServerOptions(cmd, &o->server);
  cmd->add_option("-p,--policy", o->policy,
                  "Policy name (with --rpc check: the policy whose health is checked; "
                  "not given, the whole server's)")
      ->capture_default_str()
      ->each([o](const std::string&) { o->policy_given = true; });
  cmd->add_option("--rpc", o->rpc,
                  "The call to send: 'plan' (Plan or PlanStream), or 'check' (unary "
                  "grpc.health.v1.Health/Check, the same report)")
      ->capture_default_str()
      ->check(CLI::IsMember({"plan", "check"}));
  cmd->add_option("-c,--concurrency", o->concurrency,
                  "Workers, each with one request (or one stream session) in flight")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--connections", o->connections, "gRPC connections shared by the workers")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  auto* n = cmd->add_option("-n,--count", o->count, "Requests in all (instead of a duration)")
                ->check(CLI::Range(int64_t{1}, int64_t{1} << 40));
  cmd->add_option("-d,--duration", o->duration, "Seconds to run")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0))
      ->excludes(n);
  cmd->add_flag("--stream", o->stream,
                "Use PlanStream sessions instead of unary Plan (not with --rpc check)");
  cmd->add_option("--timeout", o->timeout, "Deadline per unary request, seconds")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "One JSON object instead of the report");
  cmd->callback([o, exit_code] { *exit_code = RunBench(*o); });
}

}  // namespace mirage::client
