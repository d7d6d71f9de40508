#include "server/metrics/metrics_interceptor.h"

#include <grpcpp/generic/async_generic_service.h>
#include <grpcpp/server_context.h>
#include <grpcpp/support/interceptor.h>
#include <grpcpp/support/status.h>

#include <chrono>

#include "mirage/v1/planner_service.pb.h"

namespace mirage::server::metrics {
namespace {

using grpc::experimental::InterceptionHookPoints;
using grpc::experimental::ServerRpcInfo;

constexpr absl::string_view kPlanMethod = "/mirage.v1.Planner/Plan";
constexpr absl::string_view kPlanStreamMethod = "/mirage.v1.Planner/PlanStream";

// Our code names are gRPC's numbering.
static_assert(grpc::StatusCode::NOT_FOUND == 5 && grpc::StatusCode::UNAUTHENTICATED == 16);

class MetricsInterceptor final : public grpc::experimental::Interceptor {
 public:
  MetricsInterceptor(ServerMetrics* metrics, grpc::ServerContextBase* context,
                     absl::string_view method, bool streaming)
      : metrics_(metrics),
        context_(context),
        method_(method),
        streaming_(streaming),
        plan_messages_(method == kPlanMethod || method == kPlanStreamMethod),
        start_(std::chrono::steady_clock::now()),
        in_flight_(&metrics->InFlight(method)) {
    in_flight_->Increment();
    if (streaming_) metrics_->streams_active().Increment();
  }

  ~MetricsInterceptor() override {
    // No status went out (the call was cancelled or the server shut down under it).
    if (!finished_) Finish(grpc::StatusCode::CANCELLED);
    in_flight_->Decrement();
    if (streaming_) metrics_->streams_active().Decrement();
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (plan_messages_ &&
        methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE)) {
      const auto* request = static_cast<const v1::PlanRequest*>(methods->GetRecvMessage());
      if (request != nullptr) {
        current_policy_ = request->policy();
        if (!have_policy_) policy_ = current_policy_;
        have_policy_ = true;
      }
    }
    if (plan_messages_ &&
        methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_MESSAGE)) {
      const auto* response = static_cast<const v1::PlanResponse*>(methods->GetSendMessage());
      if (response != nullptr) {
        if (streaming_) {  // a stream writes only answered cycles
          metrics_->RecordPlannerCompute(current_policy_, response->compute_us() * 1e-6);
        } else {  // unary: the message goes in the status's batch, and only with OK
          pending_compute_s_ = response->compute_us() * 1e-6;
          have_pending_compute_ = true;
        }
      }
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::StatusCode sent = methods->GetSendStatus().error_code();
      if (have_pending_compute_ && sent == grpc::StatusCode::OK) {
        metrics_->RecordPlannerCompute(current_policy_, pending_compute_s_);
      }
      have_pending_compute_ = false;
      Finish(FinalCode(sent));
    }
    methods->Proceed();
  }

 private:
  // DEADLINE_EXCEEDED when the deadline passed before the status went out, as the client saw it
  // (the handler may have returned OK into the void). A client's own cancellation is not told
  // apart: the only way, ServerContext::IsCancelled(), costs ~40 us per call in gRPC 1.51's
  // synchronous server (bench/metrics_bench.cc).
  int FinalCode(grpc::StatusCode sent) const {
    if (context_ != nullptr && std::chrono::system_clock::now() >= context_->deadline()) {
      return grpc::StatusCode::DEADLINE_EXCEEDED;
    }
    return sent;
  }

  void Finish(int code) {
    finished_ = true;
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
    metrics_->RecordRequest(method_, policy_, code, elapsed.count());
  }

  ServerMetrics* const metrics_;
  grpc::ServerContextBase* const context_;
  const absl::string_view method_;  // gRPC's registered name: lives as long as the server
  const bool streaming_;
  const bool plan_messages_;  // requests are PlanRequest, responses PlanResponse
  const std::chrono::steady_clock::time_point start_;
  Gauge* const in_flight_;
  std::string policy_;          // of the first request: the label the call is counted under
  std::string current_policy_;  // of the latest request: for its response's compute time
  bool have_policy_ = false;
  bool finished_ = false;
  // A unary call's response compute time, recorded when its status is OK: gRPC shows the
  // interceptor the (empty) response of a failed call too, and a failed plan computed nothing.
  double pending_compute_s_ = 0.0;
  bool have_pending_compute_ = false;
};

}  // namespace

grpc::experimental::Interceptor* MetricsInterceptorFactory::CreateServerInterceptor(
    ServerRpcInfo* info) {
  // gRPC hands calls to unregistered methods to a generic handler (bidi streaming, a generic
  // context) under the client's method name: count them under one label, or any client could
  // add series at will. The synchronous server's own fallback is named "unknown" already.
  const char* name = info->method();
  bool unknown = name == nullptr || *name == '\0';
  if (!unknown && info->type() == ServerRpcInfo::Type::BIDI_STREAMING) {
    grpc::ServerContextBase* context = info->server_context();
    unknown = dynamic_cast<grpc::GenericCallbackServerContext*>(context) != nullptr ||
              dynamic_cast<grpc::GenericServerContext*>(context) != nullptr;
  }
  const absl::string_view method = unknown ? absl::string_view(kUnknownMethodLabel) : name;
  const bool streaming = !unknown && info->type() != ServerRpcInfo::Type::UNARY;
  return new MetricsInterceptor(metrics_, info->server_context(), method, streaming);
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>
MakeMetricsInterceptorFactory(ServerMetrics* metrics) {
  return std::make_unique<MetricsInterceptorFactory>(metrics);
}

}  // namespace mirage::server::metrics
