#ifndef MIRAGE_SERVER_METRICS_METRICS_INTERCEPTOR_H_
#define MIRAGE_SERVER_METRICS_METRICS_INTERCEPTOR_H_

#include <grpcpp/support/server_interceptor.h>

#include <memory>
#include <string>

#include "absl/strings/string_view.h"

#include "server/metrics/server_metrics.h"

namespace mirage::server::metrics {

// The method label of calls to methods the server does not register (gRPC answers them
// UNIMPLEMENTED; a generic service's calls would be counted here too).
inline constexpr char kUnknownMethodLabel[] = "unknown";

// A gRPC server interceptor factory that records, for every RPC of the server it is installed
// in (health and reflection included), mirage_in_flight_requests while it runs,
// mirage_streams_active for streaming calls, and at the end mirage_requests_total and
// mirage_request_duration_seconds with its final status code (CANCELLED when the call ended
// without sending one). For mirage.v1.Planner Plan and PlanStream it also reads the policy from
// the (first) PlanRequest and records each PlanResponse's compute_us in
// mirage_planner_compute_seconds, so the service itself records nothing. Latency runs from the
// call reaching a server thread to its status going out. gRPC 1.51 rejects a request over the
// receive size limit in its core, before any interceptor exists: those calls are not counted.
//   builder.experimental().SetInterceptorCreators(...MakeMetricsInterceptorFactory(&metrics)...)
class MetricsInterceptorFactory final
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  // 'metrics' must outlive the server.
  explicit MetricsInterceptorFactory(ServerMetrics* metrics) : metrics_(metrics) {}

  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;

 private:
  ServerMetrics* metrics_;
};

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>
MakeMetricsInterceptorFactory(ServerMetrics* metrics);

}  // namespace mirage::server::metrics

#endif  // MIRAGE_SERVER_METRICS_METRICS_INTERCEPTOR_H_
