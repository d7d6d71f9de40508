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
#include "robot_bridge/request_pool.h"

namespace mirage::robot_bridge {

// Requests to the planning servers that the control loop does not wait for - the pipelined
// link of docs/remote_planning.md over the real network. Each of 'workers' threads owns a
// PlannerLink of its own (the link is not thread-safe; each has its channels, its replica
// rotation and backoff), takes one request at a time and files its answer; the control loop
// submits and polls without blocking, so at most 'workers' requests are in flight. An answer's
// arrival on the robot's clock is the Poll's 'now' less the wall time since it came (never
// before it was sent), so the round trips measured are not rounded to the control period.
class AsyncPlanner : public RequestPool {
 public:
  using Clock = std::chrono::steady_clock;
  using LinkFactory = std::function<absl::StatusOr<std::unique_ptr<PlannerLink>>()>;

  // 'workers' in [1, 64] links from 'make_link'; its error, or InvalidArgument for the count.
  static absl::StatusOr<std::unique_ptr<AsyncPlanner>> Create(const LinkFactory& make_link,
                                                              int workers);
  // Stops the workers: requests in flight finish by their deadlines, their answers dropped.
  ~AsyncPlanner() override;
  AsyncPlanner(const AsyncPlanner&) = delete;
  AsyncPlanner& operator=(const AsyncPlanner&) = delete;

  // Hands 'request' to an idle worker, to be answered within 'life_s' (its deadline); false,
  // and nothing sent, when every worker is busy.
  bool Submit(uint64_t id, v1::PlanRequest request, double now, double life_s) override;
  std::vector<Answer> Poll(double now) override;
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
    double sent_at = 0.0;  // robot time
  };
  struct Completion {
    Answer answer;  // arrived_at: when sent, until Poll
    Clock::time_point finished;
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
