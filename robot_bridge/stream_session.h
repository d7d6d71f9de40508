#ifndef MIRAGE_ROBOT_BRIDGE_STREAM_SESSION_H_
#define MIRAGE_ROBOT_BRIDGE_STREAM_SESSION_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "mirage/v1/planner_service.grpc.pb.h"

namespace mirage::robot_bridge {

// Counts the sessions not destroyed yet, so that their owner can wait for them before it lets
// go of its channels. A session's ClientContext holds a reference to its channel: were that the
// last one, the channel would be destroyed on gRPC's callback thread, which then joins itself
// (gRPC 1.51's callback queue without a background poller aborts: "prior > 0").
class SessionCount {
 public:
  // Counts one session from construction to destruction.
  class Member {
   public:
    explicit Member(std::shared_ptr<SessionCount> count);
    ~Member();
    Member(const Member&) = delete;
    Member& operator=(const Member&) = delete;

   private:
    std::shared_ptr<SessionCount> count_;
  };

  // True once none is left; false if 'timeout' passed first.
  bool WaitForNone(std::chrono::milliseconds timeout) ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  bool None() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return live_ == 0; }

  absl::Mutex mutex_;
  int live_ ABSL_GUARDED_BY(mutex_) = 0;
};

// One PlanStream call on gRPC's callback API: a request written per cycle and its response
// awaited with a deadline (a blocking Read() could not be bounded). The session holds the call
// open (a hold) until it sees the stream end or is closed, so a write never races the call's
// end; the call keeps the session alive until gRPC is done with it (OnDone), so dropping the
// last shared_ptr never blocks. Used from one thread.
class StreamSession final : public grpc::ClientBidiReactor<v1::PlanRequest, v1::PlanResponse> {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Outcome {
    kAnswered,  // 'response' is the answer
    kTimedOut,  // no answer by the deadline; Cancel() the session
    kEnded,     // the stream ended (status()): a server error, draining, the connection lost
  };

  // Starts the call on 'stub' (fails fast when the server cannot be reached).
  static std::shared_ptr<StreamSession> Open(v1::Planner::Stub* stub,
                                             std::shared_ptr<SessionCount> count);

  // Writes 'request' and waits for its response until 'deadline'. After kTimedOut the session
  // must be closed; after kEnded, status() is the stream's.
  Outcome Exchange(const v1::PlanRequest& request, Clock::time_point deadline,
                   v1::PlanResponse* response) ABSL_LOCKS_EXCLUDED(mutex_);
  // Cancels the call if it still runs and lets go of it; Exchange() ends at once after this.
  void Close();

  grpc::Status status() const ABSL_LOCKS_EXCLUDED(mutex_);

  void OnWriteDone(bool ok) override ABSL_LOCKS_EXCLUDED(mutex_);
  void OnReadDone(bool ok) override ABSL_LOCKS_EXCLUDED(mutex_);
  void OnDone(const grpc::Status& status) override ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  explicit StreamSession(std::shared_ptr<SessionCount> count);
  void Release();  // removes the hold once

  // Exchange's waits: true once 'ready' holds, false if 'deadline' passed first.
  bool AwaitUntil(bool (StreamSession::*ready)() const, Clock::time_point deadline)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  bool Idle() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return !write_pending_ && !read_pending_; }
  bool ReadDone() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return !read_pending_; }
  bool Done() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return done_; }

  SessionCount::Member counted_;  // first, so destroyed last: after the context
  grpc::ClientContext context_;
  mutable absl::Mutex mutex_;
  // The messages being written and read. Not guarded: gRPC uses them while the write (read) is
  // pending; the flags below, under mutex_, hand them back and forth.
  v1::PlanRequest request_;
  v1::PlanResponse response_;
  bool write_pending_ ABSL_GUARDED_BY(mutex_) = false;
  bool read_pending_ ABSL_GUARDED_BY(mutex_) = false;
  bool read_ok_ ABSL_GUARDED_BY(mutex_) = false;
  bool done_ ABSL_GUARDED_BY(mutex_) = false;
  bool released_ = false;  // the hold is gone: no more operations may start (the owner's thread)
  grpc::Status status_ ABSL_GUARDED_BY(mutex_);
  std::shared_ptr<StreamSession> self_ ABSL_GUARDED_BY(mutex_);  // held by the call until OnDone
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_STREAM_SESSION_H_
