#ifndef MIRAGE_CLIENT_COMMANDS_BENCH_LOAD_H_
#define MIRAGE_CLIENT_COMMANDS_BENCH_LOAD_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "grpc/health/v1/health.grpc.pb.h"
#include "mirage/v1/planner_service.grpc.pb.h"

namespace mirage::client {

// What `mirage bench` drives.
struct LoadSpec {
  int concurrency = 1;     // requests (or stream sessions) in flight at once
  int64_t count = 0;       // requests in all; 0: until 'duration_s' has passed
  double duration_s = 10;  // used when count == 0
  bool stream = false;     // PlanStream sessions (one per worker) instead of unary Plan
  double timeout_s = 1.0;  // deadline of each unary request
};

// What the workers saw: latency of every successful request and the status codes of all.
struct LoadResult {
  std::vector<double> latency_us;
  std::map<grpc::StatusCode, int64_t> codes;
  // Health Checks answered OK whose status was not SERVING: failures, not in 'codes' or
  // 'latency_us'. Always 0 for Plan.
  int64_t not_serving = 0;
  double total_s = 0.0;
};

// Drives 'spec.concurrency' workers over 'stubs' (worker w uses stubs[w % size]) with gRPC's
// callback API: each worker keeps one request in flight and sends the next from the completion
// of the last, on gRPC's own threads, so the load generator adds no thread hand-off per request
// (a blocking client costs as much CPU as the server it measures). Stream workers carry
// planner_state from each response into the next request, as a robot does; a stream that fails
// is counted and replaced by a new one.
LoadResult RunLoad(const LoadSpec& spec, const std::vector<v1::Planner::Stub*>& stubs,
                   const v1::PlanRequest& request);

// The same workers sending the standard grpc.health.v1.Health/Check (unary only:
// 'spec.stream' must be false), so a Plan figure can be read against gRPC's own cost of a
// trivial call on the same machine, through the same client code.
LoadResult RunLoad(const LoadSpec& spec, const std::vector<grpc::health::v1::Health::Stub*>& stubs,
                   const grpc::health::v1::HealthCheckRequest& request);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_BENCH_LOAD_H_
