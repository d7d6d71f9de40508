#include "robot_bridge/async_planner.h"

#include <algorithm>
#include <chrono>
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

bool AsyncPlanner::Submit(uint64_t id, v1::PlanRequest request, double now, double life_s) {
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::max(0.0, life_s)));
  absl::MutexLock lock(&mutex_);
  if (stop_ || idle_ - static_cast<int>(jobs_.size()) <= 0) return false;
  jobs_.push_back(Job{id, std::move(request), deadline, now});
  ++in_flight_;
  return true;
}

std::vector<RequestPool::Answer> AsyncPlanner::Poll(double now) {
  std::vector<Completion> done;
  {
    absl::MutexLock lock(&mutex_);
    done.swap(done_);
    in_flight_ -= static_cast<int>(done.size());
  }
  const Clock::time_point wall_now = Clock::now();
  std::vector<Answer> out;
  out.reserve(done.size());
  for (Completion& c : done) {
    const double ago = std::chrono::duration<double>(wall_now - c.finished).count();
    const double sent_at = c.answer.arrived_at;
    c.answer.arrived_at = std::min(now, std::max(sent_at, now - ago));
    out.push_back(std::move(c.answer));
  }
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
    c.answer.id = job.id;
    c.answer.arrived_at = job.sent_at;
    c.answer.response = link->Plan(job.request, job.deadline);
    c.finished = Clock::now();
    if (c.answer.response.ok()) c.answer.server = link->last_server();
    absl::MutexLock lock(&mutex_);
    ++idle_;
    if (!stop_) done_.push_back(std::move(c));
  }
}

}  // namespace mirage::robot_bridge
