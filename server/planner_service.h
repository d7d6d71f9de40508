#ifndef MIRAGE_SERVER_PLANNER_SERVICE_H_
#define MIRAGE_SERVER_PLANNER_SERVICE_H_

#include <atomic>
#include <chrono>
#include <memory>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "server/hallucinate_rpc.h"
#include "server/policy_registry.h"

namespace mirage::server {

// The service's method kinds: Plan and PlanStream on gRPC's callback API (the planning runs on
// the thread that received the message, with no hand-off to a handler thread: the fast path),
// Hallucinate and ListPolicies synchronous (Hallucinate may compute for seconds and must not
// hold a callback thread).
using PlannerServiceBase = v1::Planner::WithCallbackMethod_Plan<
    v1::Planner::WithCallbackMethod_PlanStream<v1::Planner::Service>>;

// mirage.v1.Planner over a PolicyRegistry. Each method converts the request, calls the core
// planner and maps the status; nothing is kept between calls (state travels in the requests).
// The registry can be swapped while serving (a reload); calls in flight keep the one they
// started with.
class PlannerService final : public PlannerServiceBase {
 public:
  // The longest policy name a request may carry (model names are short; a longer one is
  // refused before any lookup).
  static constexpr size_t kMaxPolicyNameBytes = 128;

  explicit PlannerService(std::shared_ptr<const PolicyRegistry> registry);

  void SetRegistry(std::shared_ptr<const PolicyRegistry> registry) ABSL_LOCKS_EXCLUDED(mutex_);
  std::shared_ptr<const PolicyRegistry> registry() const ABSL_LOCKS_EXCLUDED(mutex_);
  // Limits of Hallucinate (the response budget is the server's max message size); defaults to
  // 4 MiB. May be called while serving.
  void SetHallucinateLimits(const HallucinateLimits& limits) ABSL_LOCKS_EXCLUDED(mutex_) {
    absl::MutexLock lock(&mutex_);
    hallucinate_limits_ = limits;
  }
  // At most 'n' Hallucinate calls compute at once (each may take seconds of a core); more get
  // RESOURCE_EXHAUSTED at once, so one client cannot take every core. Default 1.
  void SetMaxConcurrentHallucinate(int n) { max_concurrent_hallucinate_ = n; }
  // At most 'n' PlanStream sessions are open at once, over all connections; more are answered
  // UNAVAILABLE at once (another replica takes them). Default 1024.
  void SetMaxStreams(int n) { max_streams_ = n; }
  HallucinateLimits hallucinate_limits() const ABSL_LOCKS_EXCLUDED(mutex_) {
    absl::MutexLock lock(&mutex_);
    return hallucinate_limits_;
  }

  // Graceful shutdown: from here on each PlanStream ends with UNAVAILABLE ("draining") after
  // answering its next message, so robots move to another replica at a cycle boundary instead
  // of holding this one until the drain deadline. Other calls are answered as usual.
  void BeginDrain() { draining_ = true; }
  // Plan, PlanStream and Hallucinate calls running now (streams count while open).
  int in_flight() const { return in_flight_.load(); }

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* context,
                                 const v1::PlanRequest* request,
                                 v1::PlanResponse* response) override;
  grpc::ServerBidiReactor<v1::PlanRequest, v1::PlanResponse>* PlanStream(
      grpc::CallbackServerContext* context) override;
  grpc::Status Hallucinate(grpc::ServerContext* context, const v1::HallucinateRequest* request,
                           v1::HallucinateResponse* response) override;
  grpc::Status ListPolicies(grpc::ServerContext* context, const v1::ListPoliciesRequest* request,
                            v1::ListPoliciesResponse* response) override;

 private:
  class StreamReactor;

  // One cycle for 'request' against 'registry': DEADLINE_EXCEEDED without planning when
  // 'deadline' (the call's; every PlanStream message has its stream's) is less than gRPC's
  // deadline resolution (1 ms) away, which cannot be told from passed; instead of a command
  // finished more than that after it; and between the steps of a lookahead's horizon once it
  // would be. INVALID_ARGUMENT for a policy name over kMaxPolicyNameBytes, NOT_FOUND (quoting
  // the name cut short) for an unknown one.
  grpc::Status PlanOnce(const PolicyRegistry& registry, const v1::PlanRequest& request,
                        std::chrono::system_clock::time_point deadline,
                        v1::PlanResponse* response) const;

  // Counts a call in one of the counters (in_flight_, hallucinating_, streams_) while it lives.
  class CallScope {
   public:
    explicit CallScope(std::atomic<int>* count) : count_(count), at_start_(++*count_) {}
    ~CallScope() { --*count_; }
    CallScope(const CallScope&) = delete;
    CallScope& operator=(const CallScope&) = delete;
    int at_start() const { return at_start_; }  // the count with this call, when it began

   private:
    std::atomic<int>* count_;
    int at_start_;
  };

  std::atomic<int> in_flight_{0};
  std::atomic<int> hallucinating_{0};
  std::atomic<int> max_concurrent_hallucinate_{1};
  std::atomic<int> streams_{0};
  std::atomic<int> max_streams_{1024};
  std::atomic<bool> draining_{false};
  mutable absl::Mutex mutex_;
  std::shared_ptr<const PolicyRegistry> registry_ ABSL_GUARDED_BY(mutex_);
  HallucinateLimits hallucinate_limits_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace mirage::server

#endif  // MIRAGE_SERVER_PLANNER_SERVICE_H_
