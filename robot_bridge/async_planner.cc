#include "robot_bridge/async_planner.h"

#include <algorithm>
#include <utility>

namespace mirage::robot_bridge {

absl::StatusOr<std::unique_ptr<AsyncPlanner>> AsyncPlanner::Create(const LinkFactory& make_link,
                                                                   int workers) {
  if (workers < 1 || workers > 64) {
    return absl::InvalidArgumentError("the pipelined link needs 1 to 64 requests in flight");
  }
  std::vector<std::unique_ptr<PlannerLink>> links;
  for (int i = 0; i < workers; ++i) {
    absl::StatusOr<std::unique_ptr<PlannerLink>> link = make_link();
    if (!link.ok()) return link.status();
    links.push_back(std::move(*link));
  }
  return std::unique_ptr<AsyncPlanner>(new AsyncPlanner(std::move(links)));
}

AsyncPlanner::AsyncPlanner(std::vector<std::unique_ptr<PlannerLink>> links)
    : links_(std::move(links)) {
  {
    absl::MutexLock lock(&mutex_);
    idle_ = static_cast<int>(links_.size());
  }
  for (const std::unique_ptr<PlannerLink>& link : links_) {
    threads_.emplace_back([this, l = link.get()] { Work(l); });
  }
}

AsyncPlanner::~AsyncPlanner() {
  {
    absl::MutexLock lock(&mutex_);
    stop_ = true;
  }
  for (std::thread& t : threads_) t.join();
}

bool AsyncPlanner::Submit(uint64_t id, v1::PlanRequest request, Clock::time_point deadline) {
  absl::MutexLock lock(&mutex_);
  if (stop_ || idle_ - static_cast<int>(jobs_.size()) <= 0) return false;
  jobs_.push_back(Job{id, std::move(request), deadline});
  ++in_flight_;
  return true;
}

std::vector<AsyncPlanner::Completion> AsyncPlanner::Poll() {
  absl::MutexLock lock(&mutex_);
  std::vector<Completion> out;
  out.swap(done_);
  in_flight_ -= static_cast<int>(out.size());
  return out;
}

int AsyncPlanner::WaitForConnected(Clock::time_point deadline) {
  int fewest = -1;
  for (const std::unique_ptr<PlannerLink>& link : links_) {
    const int n = link->WaitForConnected(deadline);
    fewest = fewest < 0 ? n : std::min(fewest, n);
  }
  return std::max(0, fewest);
}

int AsyncPlanner::in_flight() const {
  absl::MutexLock lock(&mutex_);
  return in_flight_;
}

void AsyncPlanner::Work(PlannerLink* link) {
  while (true) {
    Job job;
    {
      absl::MutexLock lock(&mutex_);
      mutex_.Await(absl::Condition(this, &AsyncPlanner::HasJobOrStop));
      if (stop_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      --idle_;
    }
    Completion c;
    c.id = job.id;
    c.response = link->Plan(job.request, job.deadline);
    c.finished = Clock::now();
    if (c.response.ok()) c.server = link->last_server();
    absl::MutexLock lock(&mutex_);
    ++idle_;
    if (!stop_) done_.push_back(std::move(c));
  }
}

}  // namespace mirage::robot_bridge
