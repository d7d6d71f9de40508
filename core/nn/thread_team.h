#ifndef MIRAGE_CORE_NN_THREAD_TEAM_H_
#define MIRAGE_CORE_NN_THREAD_TEAM_H_

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mirage::nn {

// A fixed team of threads that runs one task on every member and waits for all of them:
// Run(f) calls f(0) on the calling thread and f(1) .. f(size-1) on the workers. Made for
// per-step data parallelism, where starting threads each step would cost more than the step.
class ThreadTeam {
 public:
  explicit ThreadTeam(int size);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  void Run(const std::function<void(int)>& task);

 private:
  void Work(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* task_ = nullptr;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace mirage::nn

#endif  // MIRAGE_CORE_NN_THREAD_TEAM_H_
