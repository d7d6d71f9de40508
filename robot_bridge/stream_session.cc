#include "robot_bridge/stream_session.h"

#include <utility>

#include "absl/time/time.h"

namespace mirage::robot_bridge {

SessionCount::Member::Member(std::shared_ptr<SessionCount> count) : count_(std::move(count)) {
  absl::MutexLock lock(&count_->mutex_);
  ++count_->live_;
}

SessionCount::Member::~Member() {
  absl::MutexLock lock(&count_->mutex_);
  --count_->live_;  // a WaitForNone waiting on it wakes as the lock is released
}

bool SessionCount::WaitForNone(std::chrono::milliseconds timeout) {
  absl::MutexLock lock(&mutex_);
  return mutex_.AwaitWithTimeout(absl::Condition(this, &SessionCount::None),
                                 absl::FromChrono(timeout));
}

StreamSession::StreamSession(std::shared_ptr<SessionCount> count) : counted_(std::move(count)) {
  context_.set_wait_for_ready(false);  // a dead server fails the call at once
}

std::shared_ptr<StreamSession> StreamSession::Open(v1::Planner::Stub* stub,
                                                   std::shared_ptr<SessionCount> count) {
  std::shared_ptr<StreamSession> session(new StreamSession(std::move(count)));
  {
    absl::MutexLock lock(&session->mutex_);
    session->self_ = session;
  }
  stub->async()->PlanStream(&session->context_, session.get());
  session->AddHold();
  session->StartCall();
  return session;
}

StreamSession::Outcome StreamSession::Exchange(const v1::PlanRequest& request,
                                               Clock::time_point deadline,
                                               v1::PlanResponse* response) {
  if (released_) return Outcome::kEnded;
  {
    absl::MutexLock lock(&mutex_);
    // The previous cycle's write may still be completing (its answer came first).
    if (!AwaitUntil(&StreamSession::Idle, deadline)) return Outcome::kTimedOut;
    request_ = request;
    response_.Clear();
    write_pending_ = true;
    read_pending_ = true;
    read_ok_ = false;
  }
  StartWrite(&request_);
  StartRead(&response_);
  {
    absl::MutexLock lock(&mutex_);
    if (!AwaitUntil(&StreamSession::ReadDone, deadline)) return Outcome::kTimedOut;
    if (read_ok_) {
      *response = std::move(response_);
      return Outcome::kAnswered;
    }
  }
  // No answer: the stream ended (maybe before this cycle: a draining server ends it after its
  // last answer). Its status comes once the hold is gone.
  Release();
  absl::MutexLock lock(&mutex_);
  if (!AwaitUntil(&StreamSession::Done, deadline)) return Outcome::kTimedOut;
  return Outcome::kEnded;
}

bool StreamSession::AwaitUntil(bool (StreamSession::*ready)() const, Clock::time_point deadline) {
  return mutex_.AwaitWithTimeout(absl::Condition(this, ready),
                                 absl::FromChrono(deadline - Clock::now()));
}

void StreamSession::Close() {
  if (released_) return;
  context_.TryCancel();
  Release();
}

void StreamSession::Release() {
  if (released_) return;
  released_ = true;
  RemoveHold();
}

grpc::Status StreamSession::status() const {
  absl::MutexLock lock(&mutex_);
  return status_;
}

// The callbacks below wake an Exchange waiting on their flag as they release the lock.
void StreamSession::OnWriteDone(bool /*ok*/) {
  // A failed write fails the read as well; the read decides the cycle.
  absl::MutexLock lock(&mutex_);
  write_pending_ = false;
}

void StreamSession::OnReadDone(bool ok) {
  absl::MutexLock lock(&mutex_);
  read_pending_ = false;
  read_ok_ = ok;
}

void StreamSession::OnDone(const grpc::Status& status) {
  std::shared_ptr<StreamSession> self;  // released last: this may be the final reference
  absl::MutexLock lock(&mutex_);
  done_ = true;
  status_ = status;
  self = std::move(self_);
}

}  // namespace mirage::robot_bridge
