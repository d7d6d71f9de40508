#include "robot_bridge/planner_link.h"

#include <grpcpp/grpcpp.h>

#include <utility>

#include "absl/strings/str_cat.h"
#include "client/service/planner_client.h"
#include "proto/convert/grpc_status.h"
#include "robot_bridge/replica_set.h"
#include "robot_bridge/stream_session.h"

namespace mirage::robot_bridge {
namespace {

using Clock = std::chrono::steady_clock;

// An attempt needs at least this much time; with less left, the request ends without it.
constexpr Clock::duration kMinAttempt = std::chrono::milliseconds(1);

// The codes that say "this replica, not this request": try another one.
bool Retryable(grpc::StatusCode code) {
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::DEADLINE_EXCEEDED;
}

absl::Status NoTimeLeft() {
  return absl::DeadlineExceededError("the deadline passed before any planning server was asked");
}

absl::Status NoAnswer(const std::string& target, Clock::duration waited) {
  return absl::DeadlineExceededError(
      absl::StrCat(target, ": no answer on the stream within ",
                   std::chrono::duration<double, std::milli>(waited).count(), " ms"));
}

// Unary Plan calls, round-robin over the replicas that are up.
class UnaryLink final : public PlannerLink {
 public:
  explicit UnaryLink(std::unique_ptr<ReplicaSet> replicas) : replicas_(std::move(replicas)) {}

  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request,
                                        Clock::time_point deadline) override {
    ++replicas_->counters().requests;
    ReplicaSet::Round round(static_cast<size_t>(replicas_->size()));
    absl::Status last = NoTimeLeft();
    for (;;) {
      const Clock::time_point now = Clock::now();
      if (deadline - now < kMinAttempt) break;
      const int i = replicas_->Pick(round, next_, now);
      if (i < 0) break;
      const Clock::time_point attempt_deadline = replicas_->AttemptDeadline(round, now, deadline);
      v1::Planner::Stub* stub = replicas_->BeginAttempt(i, &round, now);
      next_ = (i + 1) % replicas_->size();
      grpc::ClientContext context;
      context.set_wait_for_ready(false);
      context.set_deadline(std::chrono::system_clock::now() + (attempt_deadline - Clock::now()));
      v1::PlanResponse response;
      const grpc::Status s = stub->Plan(&context, request, &response);
      if (s.ok()) {
        replicas_->Answered(i);
        last_server_ = replicas_->target(i);
        return response;
      }
      last = proto_convert::FromGrpcStatus(s, replicas_->target(i));
      if (!Retryable(s.error_code())) break;
      replicas_->Failed(i, Clock::now());
    }
    ++replicas_->counters().failed;
    return last;
  }

  int WaitForConnected(Clock::time_point deadline) override {
    return replicas_->WaitForConnected(deadline);
  }
  std::string last_server() const override { return last_server_; }
  PlannerLinkStats stats() const override { return replicas_->Stats(Clock::now()); }

 private:
  std::unique_ptr<ReplicaSet> replicas_;
  int next_ = 0;
  std::string last_server_;
};

// One PlanStream session at a time, on the current replica while it works.
class StreamLink final : public PlannerLink {
 public:
  explicit StreamLink(std::unique_ptr<ReplicaSet> replicas)
      : replicas_(std::move(replicas)), count_(std::make_shared<SessionCount>()) {}

  ~StreamLink() override {
    if (session_ != nullptr) session_->Close();
    session_.reset();
    // The calls end promptly once cancelled; their reactors must not outlive the channels.
    count_->WaitForNone(std::chrono::seconds(2));
  }

  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request,
                                        Clock::time_point deadline) override {
    ++replicas_->counters().requests;
    ReplicaSet::Round round(static_cast<size_t>(replicas_->size()));
    absl::Status last = NoTimeLeft();
    for (;;) {
      const Clock::time_point now = Clock::now();
      if (deadline - now < kMinAttempt) break;
      const int i = session_ != nullptr ? current_ : replicas_->Pick(round, current_, now);
      if (i < 0) break;
      const Clock::time_point attempt_deadline = replicas_->AttemptDeadline(round, now, deadline);
      v1::Planner::Stub* stub = replicas_->BeginAttempt(i, &round, now);
      if (session_ == nullptr) {
        session_ = StreamSession::Open(stub, count_);
        ++replicas_->counters().replicas[i].sessions;
        current_ = i;
      }
      v1::PlanResponse response;
      const StreamSession::Outcome outcome =
          session_->Exchange(request, attempt_deadline, &response);
      if (outcome == StreamSession::Outcome::kAnswered) {
        replicas_->Answered(i);
        last_server_ = replicas_->target(i);
        return response;
      }
      // A draining server ends the stream with UNAVAILABLE after its last answer: this request
      // finds it ended and goes on to a session on another replica.
      bool retry = true;
      if (outcome == StreamSession::Outcome::kTimedOut) {
        last = NoAnswer(replicas_->target(i), Clock::now() - now);
      } else {
        const grpc::Status s = session_->status();
        // A stream that ends without an error and without an answer is a lost stream too.
        last = s.ok() ? absl::UnavailableError(
                            absl::StrCat(replicas_->target(i), ": the stream ended unanswered"))
                      : proto_convert::FromGrpcStatus(s, replicas_->target(i));
        retry = s.ok() || Retryable(s.error_code());
      }
      session_->Close();  // an answer that still comes would be stale
      session_.reset();
      if (!retry) break;  // the request's own error; the replica is fine
      replicas_->Failed(i, Clock::now());
      current_ = (i + 1) % replicas_->size();
    }
    ++replicas_->counters().failed;
    return last;
  }

  int WaitForConnected(Clock::time_point deadline) override {
    return replicas_->WaitForConnected(deadline);
  }
  std::string last_server() const override { return last_server_; }
  PlannerLinkStats stats() const override { return replicas_->Stats(Clock::now()); }

 private:
  std::unique_ptr<ReplicaSet> replicas_;
  std::shared_ptr<SessionCount> count_;
  std::shared_ptr<StreamSession> session_;
  int current_ = 0;  // the session's replica, or where the next session starts looking
  std::string last_server_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<PlannerLink>> PlannerLink::Create(
    const PlannerLinkOptions& options) {
  absl::StatusOr<std::unique_ptr<ReplicaSet>> replicas = ReplicaSet::Create(options);
  if (!replicas.ok()) return replicas.status();
  if (options.stream) return std::make_unique<StreamLink>(*std::move(replicas));
  return std::make_unique<UnaryLink>(*std::move(replicas));
}

}  // namespace mirage::robot_bridge
