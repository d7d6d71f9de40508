#include "server/planner_service.h"

#include <chrono>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/quote.h"
#include "core/remote/plan_ahead.h"
#include "logging/logging.h"
#include "proto/convert/grpc_status.h"
#include "proto/convert/lookahead.h"
#include "proto/convert/plan_request.h"

namespace mirage::server {

namespace {

// A failed call, at debug level (a client's bad request is not the server's problem); the
// client's policy name cut short, as in messages.
grpc::Status Logged(const char* method, const std::string& policy, grpc::Status status) {
  if (!status.ok() && logging::Enabled(logging::Level::kDebug)) {
    logging::Debug("request failed", {{"method", method},
                                      {"policy", common::QuoteForMessage(policy)},
                                      {"code", static_cast<int>(status.error_code())},
                                      {"error", status.error_message()}});
  }
  return status;
}

}  // namespace

PlannerService::PlannerService(std::shared_ptr<const PolicyRegistry> registry)
    : registry_(std::move(registry)) {}

void PlannerService::SetRegistry(std::shared_ptr<const PolicyRegistry> registry) {
  absl::MutexLock lock(&mutex_);
  registry_ = std::move(registry);
}

std::shared_ptr<const PolicyRegistry> PlannerService::registry() const {
  absl::MutexLock lock(&mutex_);
  return registry_;
}

namespace {

// gRPC keeps a server's deadlines in whole milliseconds, rounded up from the client's
// grpc-timeout, and reads its clock through a cache: a deadline less than that resolution
// away cannot be told from one that has passed (a client's "1u" is 1 ms here), so before
// planning it counts as passed - no planning for an answer the client may no longer wait for.
// Once planned, an answer counts as late only when it is past its deadline by more than the
// resolution, so one that may still reach the client in time is never dropped.
constexpr std::chrono::milliseconds kDeadlineResolution{1};

bool Unbounded(std::chrono::system_clock::time_point deadline) {
  return deadline == std::chrono::system_clock::time_point::max();
}

// Before planning: less than the resolution away counts as passed.
bool TooLateToStart(std::chrono::system_clock::time_point deadline) {
  return !Unbounded(deadline) && std::chrono::system_clock::now() + kDeadlineResolution > deadline;
}

// After planning: passed by more than the resolution.
bool TooLateToSend(std::chrono::system_clock::time_point deadline) {
  return !Unbounded(deadline) && std::chrono::system_clock::now() - kDeadlineResolution > deadline;
}

// The moment TooLateToSend starts to hold, on the steady clock PlanAhead checks between its
// steps; none for a deadline over an hour away (no horizon plans that long, and the sum could
// overflow).
std::optional<std::chrono::steady_clock::time_point> StepDeadline(
    std::chrono::system_clock::time_point deadline) {
  if (Unbounded(deadline)) return std::nullopt;
  const auto left = (deadline - std::chrono::system_clock::now()) + kDeadlineResolution;
  if (left > std::chrono::hours(1)) return std::nullopt;
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(left);
}

}  // namespace

grpc::Status PlannerService::PlanOnce(const PolicyRegistry& registry,
                                      const v1::PlanRequest& request,
                                      std::chrono::system_clock::time_point deadline,
                                      v1::PlanResponse* response) const {
  // An answer past its deadline is one the client no longer waits for: no planning for it.
  // Planning itself is bounded by the request's sizes (docs/service.md), so a call that starts
  // in time cannot keep a core long after its deadline; its late command is dropped below.
  if (TooLateToStart(deadline)) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "the deadline had passed before planning began; nothing was planned");
  }
  if (request.policy().size() > kMaxPolicyNameBytes) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        absl::StrCat("policy is ", request.policy().size(),
                                     " bytes long; a policy name has at most ", kMaxPolicyNameBytes,
                                     " (see ListPolicies)"));
  }
  const planning::Planner* planner = registry.Find(request.policy());
  if (planner == nullptr) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND,
                        absl::StrCat("unknown policy ", common::QuoteForMessage(request.policy()),
                                     "; this server has: ", absl::StrJoin(registry.Names(), ", ")));
  }
  absl::StatusOr<planning::PlanInput> input = proto_convert::ToPlanInput(request);
  if (!input.ok()) return proto_convert::ToGrpcStatus(input.status());
  // With a lookahead the command is for the moment it applies, with a horizon after it
  // (docs/remote_planning.md); its work is bounded by the lookahead's sizes.
  std::optional<remote::PlanAheadOutput> ahead;
  absl::StatusOr<planning::PlanOutput> output;
  if (request.has_lookahead()) {
    const auto start = std::chrono::steady_clock::now();
    // A horizon stops between steps once its answer would be late.
    absl::StatusOr<remote::PlanAheadOutput> planned =
        remote::PlanAhead(*planner, *input, proto_convert::ToLookahead(request.lookahead()),
                          robot::Limits{}, StepDeadline(deadline));
    if (!planned.ok()) return proto_convert::ToGrpcStatus(planned.status());
    ahead = std::move(*planned);
    output = ahead->first;
    output->diagnostics.compute_us =  // every step's planning, not the first's alone
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  } else {
    output = planner->Plan(*input);
  }
  if (!output.ok()) return proto_convert::ToGrpcStatus(output.status());
  // A command ready after the deadline is not sent as if in time.
  if (TooLateToSend(deadline)) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "the deadline passed while planning; the command was dropped");
  }
  proto_convert::ToPlanResponse(*output, planner->info().version, response);
  if (ahead) proto_convert::ToHorizon(*ahead, response);
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* PlannerService::Plan(grpc::CallbackServerContext* context,
                                               const v1::PlanRequest* request,
                                               v1::PlanResponse* response) {
  const CallScope scope(&in_flight_);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (context->IsCancelled()) {
    reactor->Finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
  } else {
    reactor->Finish(Logged("Plan", request->policy(),
                           PlanOnce(*registry(), *request, context->deadline(), response)));
  }
  return reactor;
}

// One PlanStream session: read a request, plan, write the response, read the next. A bad
// message ends the stream with its status (the robot must not act on a stale reply); so does
// draining, after the next answered cycle.
class PlannerService::StreamReactor final
    : public grpc::ServerBidiReactor<v1::PlanRequest, v1::PlanResponse> {
 public:
  StreamReactor(PlannerService* service, grpc::CallbackServerContext* context)
      : service_(service),
        context_(context),
        scope_(&service->in_flight_),
        session_(&service->streams_) {
    if (const int max = service->max_streams_.load(); session_.at_start() > max) {
      Finish(Logged("PlanStream", "",
                    grpc::Status(grpc::StatusCode::UNAVAILABLE,
                                 absl::StrCat("at capacity: this server holds at most ", max,
                                              " PlanStream sessions; open the session on "
                                              "another replica"))));
      return;
    }
    StartRead(&request_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {  // the client closed its side, or the call was cancelled
      Finish(grpc::Status::OK);
      return;
    }
    response_.Clear();
    grpc::Status s =
        service_->PlanOnce(*service_->registry(), request_, context_->deadline(), &response_);
    if (!s.ok()) {
      Finish(Logged("PlanStream", request_.policy(), std::move(s)));
      return;
    }
    StartWrite(&response_);
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {  // the client went away
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      return;
    }
    if (service_->draining_) {
      Finish(grpc::Status(grpc::StatusCode::UNAVAILABLE,
                          "server shutting down: continue the session on another replica"));
      return;
    }
    StartRead(&request_);
  }

  void OnDone() override { delete this; }

 private:
  PlannerService* service_;
  grpc::CallbackServerContext* context_;  // the call's, alive until OnDone
  CallScope scope_;
  CallScope session_;  // in streams_
  v1::PlanRequest request_;
  v1::PlanResponse response_;
};

grpc::ServerBidiReactor<v1::PlanRequest, v1::PlanResponse>* PlannerService::PlanStream(
    grpc::CallbackServerContext* context) {
  return new StreamReactor(this, context);
}

grpc::Status PlannerService::Hallucinate(grpc::ServerContext* context,
                                         const v1::HallucinateRequest* request,
                                         v1::HallucinateResponse* response) {
  // The server's hallucination settings are the pipeline defaults (what the models train on).
  static const hallucination::HallucinationConfig kDefaults;
  const CallScope scope(&in_flight_);
  const CallScope computing(&hallucinating_);
  if (computing.at_start() > max_concurrent_hallucinate_.load()) {
    return Logged("Hallucinate", "",
                  grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                               absl::StrCat("the server computes at most ",
                                            max_concurrent_hallucinate_.load(),
                                            " Hallucinate requests at once; retry later")));
  }
  return Logged("Hallucinate", "",
                HandleHallucinate(
                    *request, kDefaults, hallucinate_limits(),
                    [context] { return context->IsCancelled(); }, response));
}

grpc::Status PlannerService::ListPolicies(grpc::ServerContext*, const v1::ListPoliciesRequest*,
                                          v1::ListPoliciesResponse* response) {
  const std::shared_ptr<const PolicyRegistry> registry = this->registry();
  for (const auto& [name, planner] : registry->planners()) {
    v1::Policy* p = response->add_policies();
    proto_convert::ToPolicy(planner->info(), p);
    p->set_name(name);
  }
  return grpc::Status::OK;
}

}  // namespace mirage::server
