#include "robot_bridge/stream_session.h"

#include <utility>

namespace mirage::robot_bridge {

SessionCount::Member::Member(std::shared_ptr<SessionCount> count) : count_(std::move(count)) {
  std::lock_guard<std::mutex> lock(count_->mutex_);
  ++count_->live_;
}

SessionCount::Member::~Member() {
  std::lock_guard<std::mutex> lock(count_->mutex_);
  if (--count_->live_ == 0) count_->changed_.notify_all();
}

bool SessionCount::WaitForNone(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [this] { return live_ == 0; });
}

StreamSession::StreamSession(std::shared_ptr<SessionCount> count) : counted_(std::move(count)) {
  context_.set_wait_for_ready(false);  // a dead server fails the call at once
}

std::shared_ptr<StreamSession> StreamSession::Open(v1::Planner::Stub* stub,
                                                   std::shared_ptr<SessionCount> count) {
  std::shared_ptr<StreamSession> session(new StreamSession(std::move(count)));
  session->self_ = session;
  stub->async()->PlanStream(&session->context_, session.get());
  session->AddHold();
  session->StartCall();
  return session;
}

StreamSession::Outcome StreamSession::Exchange(const v1::PlanRequest& request,
                                               Clock::time_point deadline,
                                               v1::PlanResponse* response) {
  if (released_) return Outcome::kEnded;
  std::unique_lock<std::mutex> lock(mutex_);
  // The previous cycle's write may still be completing (its answer came first).
  const auto idle = [this] { return !write_pending_ && !read_pending_; };
  if (!changed_.wait_until(lock, deadline, idle)) return Outcome::kTimedOut;
  request_ = request;
  response_.Clear();
  write_pending_ = true;
  read_pending_ = true;
  read_ok_ = false;
  lock.unlock();
  StartWrite(&request_);
  StartRead(&response_);
  lock.lock();
  if (!changed_.wait_until(lock, deadline, [this] { return !read_pending_; })) {
    return Outcome::kTimedOut;
  }
  if (read_ok_) {
    *response = std::move(response_);
    return Outcome::kAnswered;
  }
  // No answer: the stream ended (maybe before this cycle: a draining server ends it after its
  // last answer). Its status comes once the hold is gone.
  lock.unlock();
  Release();
  lock.lock();
  if (!changed_.wait_until(lock, deadline, [this] { return done_; })) return Outcome::kTimedOut;
  return Outcome::kEnded;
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
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void StreamSession::OnWriteDone(bool /*ok*/) {
  // A failed write fails the read as well; the read decides the cycle.
  std::lock_guard<std::mutex> lock(mutex_);
  write_pending_ = false;
  changed_.notify_all();
}

void StreamSession::OnReadDone(bool ok) {
  std::lock_guard<std::mutex> lock(mutex_);
  read_pending_ = false;
  read_ok_ = ok;
  changed_.notify_all();
}

void StreamSession::OnDone(const grpc::Status& status) {
  std::shared_ptr<StreamSession> self;  // released last: this may be the final reference
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = true;
  status_ = status;
  changed_.notify_all();
  self = std::move(self_);
}

}  // namespace mirage::robot_bridge
