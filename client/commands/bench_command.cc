// `mirage bench`: a load generator for a planning server (ghz-style report).
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/commands/commands.h"
#include "client/commands/server_options.h"
#include "client/service/channel.h"
#include "mirage/v1/planner_service.grpc.pb.h"

namespace mirage::client {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchOptions {
  ChannelOptions server;
  std::string policy = "hlsd-1.0";
  int concurrency = 1;
  int connections = 1;
  int64_t count = 0;       // 0: run for 'duration'
  double duration = 10.0;  // s
  bool stream = false;
  double timeout = 1.0;  // per request, s
  bool json = false;
};

// What one worker saw.
struct WorkerResult {
  std::vector<double> latency_us;  // successful requests
  std::map<grpc::StatusCode, int64_t> codes;
};

// An open-field 720-beam request with a cylinder ahead: the typical work of one cycle.
v1::PlanRequest BenchRequest(const std::string& policy) {
  v1::PlanRequest r;
  r.set_policy(policy);
  v1::LaserScan* s = r.mutable_scan();
  const double a0 = -2.35619449, inc = 2.0 * 2.35619449 / 719.0;
  s->set_angle_min(static_cast<float>(a0));
  s->set_angle_increment(static_cast<float>(inc));
  s->set_angle_max(static_cast<float>(a0 + 719 * inc));
  s->set_range_min(0.0f);
  s->set_range_max(30.0f);
  for (int i = 0; i < 720; ++i) {
    const double a = a0 + i * inc;
    s->add_ranges(std::abs(a) < 0.1 ? 1.5f : std::abs(a) < 1.2 ? 4.0f : 2.0f);
  }
  r.mutable_goal()->mutable_robot_frame()->set_x(5.0);
  r.mutable_goal()->mutable_robot_frame()->set_y(0.5);
  r.mutable_velocity()->set_v(0.5);
  return r;
}

// Takes a ticket for one more request; false when the run is over.
bool Ticket(const BenchOptions& o, std::atomic<int64_t>* issued, Clock::time_point end) {
  if (o.count > 0) return issued->fetch_add(1) < o.count;
  return Clock::now() < end;
}

void UnaryWorker(const BenchOptions& o, v1::Planner::Stub* stub, const v1::PlanRequest& request,
                 std::atomic<int64_t>* issued, Clock::time_point end, WorkerResult* out) {
  while (Ticket(o, issued, end)) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::microseconds(static_cast<int64_t>(o.timeout * 1e6)));
    v1::PlanResponse response;
    const Clock::time_point t0 = Clock::now();
    const grpc::Status s = stub->Plan(&context, request, &response);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    ++out->codes[s.error_code()];
    if (s.ok()) out->latency_us.push_back(us);
  }
}

void StreamWorker(const BenchOptions& o, v1::Planner::Stub* stub, v1::PlanRequest request,
                  std::atomic<int64_t>* issued, Clock::time_point end, WorkerResult* out) {
  while (Ticket(o, issued, end)) {  // a stream per session; a new one after an error
    grpc::ClientContext context;
    auto stream = stub->PlanStream(&context);
    bool first = true;
    grpc::Status s;
    while (first || Ticket(o, issued, end)) {
      first = false;
      const Clock::time_point t0 = Clock::now();
      v1::PlanResponse response;
      if (!stream->Write(request) || !stream->Read(&response)) break;
      out->latency_us.push_back(
          std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      ++out->codes[grpc::StatusCode::OK];
      request.set_planner_state(response.planner_state());
    }
    stream->WritesDone();
    s = stream->Finish();
    if (!s.ok()) ++out->codes[s.error_code()];
    request.clear_planner_state();
  }
}

const char* CodeName(grpc::StatusCode c) {
  switch (c) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    default:
      return "OTHER";
  }
}

int RunBench(const BenchOptions& o) {
  std::vector<std::unique_ptr<v1::Planner::Stub>> stubs;
  for (int k = 0; k < o.connections; ++k) {
    // Distinct channel ids: distinct connections.
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = MakeChannel(o.server, k + 1);
    if (!channel.ok()) {
      std::fprintf(stderr, "mirage bench: %s\n", std::string(channel.status().message()).c_str());
      return 2;
    }
    stubs.push_back(v1::Planner::NewStub(*channel));
  }
  const v1::PlanRequest request = BenchRequest(o.policy);
  std::atomic<int64_t> issued{0};
  std::vector<WorkerResult> results(static_cast<size_t>(o.concurrency));
  const Clock::time_point start = Clock::now();
  const Clock::time_point end =
      start + std::chrono::microseconds(static_cast<int64_t>(o.duration * 1e6));
  std::vector<std::thread> workers;
  for (int w = 0; w < o.concurrency; ++w) {
    v1::Planner::Stub* stub = stubs[static_cast<size_t>(w % o.connections)].get();
    WorkerResult* out = &results[static_cast<size_t>(w)];
    workers.emplace_back([&o, stub, &request, &issued, end, out] {
      if (o.stream) {
        StreamWorker(o, stub, request, &issued, end, out);
      } else {
        UnaryWorker(o, stub, request, &issued, end, out);
      }
    });
  }
  for (std::thread& t : workers) t.join();
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();

  std::vector<double> all;
  std::map<grpc::StatusCode, int64_t> codes;
  for (const WorkerResult& r : results) {
    all.insert(all.end(), r.latency_us.begin(), r.latency_us.end());
    for (const auto& [c, n] : r.codes) codes[c] += n;
  }
  std::sort(all.begin(), all.end());
  int64_t count = 0;
  for (const auto& [c, n] : codes) count += n;
  auto pct = [&all](double p) {
    if (all.empty()) return 0.0;
    const size_t i =
        std::min(all.size() - 1, static_cast<size_t>(p / 100.0 * static_cast<double>(all.size())));
    return all[i];
  };
  double mean = 0.0;
  for (double v : all) mean += v;
  mean = all.empty() ? 0.0 : mean / static_cast<double>(all.size());
  const double qps = static_cast<double>(all.size()) / total_s;
  if (o.json) {
    std::string code_json;
    for (const auto& [c, n] : codes) {
      code_json += absl::StrFormat("%s\"%s\": %d", code_json.empty() ? "" : ", ", CodeName(c), n);
    }
    absl::PrintF(
        "{\"policy\": \"%s\", \"mode\": \"%s\", \"concurrency\": %d, \"connections\": %d, "
        "\"count\": %d, \"ok\": %d, \"total_s\": %.3f, \"qps\": %.1f, \"mean_us\": %.1f, "
        "\"p50_us\": %.1f, \"p90_us\": %.1f, \"p99_us\": %.1f, \"max_us\": %.1f, "
        "\"codes\": {%s}}\n",
        o.policy, o.stream ? "stream" : "unary", o.concurrency, o.connections, count,
        static_cast<int64_t>(all.size()), total_s, qps, mean, pct(50), pct(90), pct(99),
        all.empty() ? 0.0 : all.back(), code_json);
  } else {
    std::printf("Summary (%s, policy %s, %d workers on %d connections):\n",
                o.stream ? "PlanStream" : "unary Plan", o.policy.c_str(), o.concurrency,
                o.connections);
    std::printf("  Count:        %lld\n", static_cast<long long>(count));
    std::printf("  Total:        %.2f s\n", total_s);
    std::printf("  Slowest:      %.1f us\n", all.empty() ? 0.0 : all.back());
    std::printf("  Fastest:      %.1f us\n", all.empty() ? 0.0 : all.front());
    std::printf("  Average:      %.1f us\n", mean);
    std::printf("  Requests/sec: %.1f\n\nLatency distribution:\n", qps);
    for (double p : {10.0, 25.0, 50.0, 75.0, 90.0, 95.0, 99.0, 99.9}) {
      std::printf("  %5.1f %% in %.1f us\n", p, pct(p));
    }
    std::printf("\nStatus code distribution:\n");
    for (const auto& [c, n] : codes) {
      std::printf("  [%s]  %lld responses\n", CodeName(c), static_cast<long long>(n));
    }
  }
  return codes.size() == 1 && codes.count(grpc::StatusCode::OK) == 1 ? 0 : 1;
}

}  // namespace

void RegisterBench(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "bench",
      "Load generator for a planning server: concurrent workers send Plan requests (unary, or\n"
      "one PlanStream session each) for a duration or a count, then report count, QPS,\n"
      "latency percentiles and the status codes (ghz-style). Exits 1 if any request failed");
  auto o = std::make_shared<BenchOptions>();
  AddServerOptions(cmd, &o->server);
  cmd->add_option("-p,--policy", o->policy, "Policy name")->capture_default_str();
  cmd->add_option("-c,--concurrency", o->concurrency, "Workers (threads), each one in flight")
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
  cmd->add_flag("--stream", o->stream, "Use PlanStream sessions instead of unary Plan");
  cmd->add_option("--timeout", o->timeout, "Deadline per unary request, seconds")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "One JSON object instead of the report");
  cmd->callback([o, exit_code] { *exit_code = RunBench(*o); });
}

}  // namespace mirage::client
