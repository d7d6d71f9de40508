#ifndef MIRAGE_ROBOT_BRIDGE_ASYNC_PLANNER_H_
#define MIRAGE_ROBOT_BRIDGE_ASYNC_PLANNER_H_

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "mirage/v1/planner_service.pb.h"
#include "robot_bridge/planner_link.h"

namespace mirage::robot_bridge {

// Requests to the planning servers that the control loop does not wait for - the pipelined
// link of docs/remote_planning.md. Each of 'workers' threads owns a PlannerLink of its own (the
// link is not thread-safe; each has its channels, its replica rotation and backoff), takes one
// request at a time and files its answer; the control loop submits and polls without
// blocking, so at most 'workers' requests are in flight.
class AsyncPlanner {
 public:
  using Clock = std::chrono::steady_clock;
  using LinkFactory = std::function<absl::StatusOr<std::unique_ptr<PlannerLink>>()>;

  // A finished request: its answer or error, when it finished and who answered.
  struct Completion {
    uint64_t id = 0;
    absl::StatusOr<v1::PlanResponse> response;
    Clock::time_point finished;
    std::string server;
  };

  // 'workers' in [1, 64] links from 'make_link'; its error, or InvalidArgument for the count.
  static absl::StatusOr<std::unique_ptr<AsyncPlanner>> Create(const LinkFactory& make_link,
                                                              int workers);
  // Stops the workers: requests in flight finish by their deadlines, their answers dropped.
  ~AsyncPlanner();
  AsyncPlanner(const AsyncPlanner&) = delete;
  AsyncPlanner& operator=(const AsyncPlanner&) = delete;

  // Hands 'request' (numbered 'id' by the caller) to an idle worker, to be answered by
  // 'deadline'; false, and nothing sent, when every worker is busy.
  bool Submit(uint64_t id, v1::PlanRequest request, Clock::time_point deadline);
  // The requests that finished since the last call, in the order they finished.
  std::vector<Completion> Poll();
  // Waits for every worker's connections, as PlannerLink::WaitForConnected; the fewest any
  // worker connected.
  int WaitForConnected(Clock::time_point deadline);
  // Requests submitted and not yet polled as finished.
  int in_flight() const;
  int workers() const { return static_cast<int>(links_.size()); }

 private:
  struct Job {
    uint64_t id = 0;
    v1::PlanRequest request;
    Clock::time_point deadline;
  };
  explicit AsyncPlanner(std::vector<std::unique_ptr<PlannerLink>> links);
  void Work(PlannerLink* link);
  bool HasJobOrStop() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
    return stop_ || !jobs_.empty();
  }

  std::vector<std::unique_ptr<PlannerLink>> links_;
  std::vector<std::thread> threads_;
  mutable absl::Mutex mutex_;
  std::deque<Job> jobs_ ABSL_GUARDED_BY(mutex_);
  std::vector<Completion> done_ ABSL_GUARDED_BY(mutex_);
  int idle_ ABSL_GUARDED_BY(mutex_) = 0;
  int in_flight_ ABSL_GUARDED_BY(mutex_) = 0;
  bool stop_ ABSL_GUARDED_BY(mutex_) = false;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_ASYNC_PLANNER_H_
