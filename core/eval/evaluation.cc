#include "core/eval/evaluation.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace mirage::eval {

Summary Summarize(const std::vector<RunRecord>& runs) {
  Summary s;
  s.runs = static_cast<int>(runs.size());
  if (runs.empty()) return s;
  double time_sum = 0.0, score_sum = 0.0, score_4_8_sum = 0.0, path_sum = 0.0;
  std::vector<double> medians;
  medians.reserve(runs.size());
  for (const RunRecord& r : runs) {
    if (r.result.success) {
      ++s.successes;
      time_sum += r.result.time;
    }
    if (r.result.collision) ++s.collisions;
    if (r.result.timeout) ++s.timeouts;
    score_sum += r.result.score;
    score_4_8_sum += r.result.score_4_8;
    path_sum += r.path_length;
    medians.push_back(r.compute_us_p50);
    s.compute_us_p99 = std::max(s.compute_us_p99, r.compute_us_p99);
    s.plan_errors += r.plan_errors;
    if (r.plan_errors > 0) ++s.runs_with_plan_errors;
  }
  const double n = static_cast<double>(runs.size());
  s.success_rate = s.successes / n;
  s.collision_rate = s.collisions / n;
  s.timeout_rate = s.timeouts / n;
  s.mean_time = s.successes > 0 ? time_sum / s.successes : 0.0;
  s.mean_score = score_sum / n;
  s.mean_score_4_8 = score_4_8_sum / n;
  s.mean_path_length = path_sum / n;
  std::sort(medians.begin(), medians.end());
  const size_t m = medians.size();
  s.compute_us_p50 = m % 2 == 1 ? medians[m / 2] : 0.5 * (medians[m / 2 - 1] + medians[m / 2]);
  return s;
}

std::vector<RunRecord> Evaluate(const std::vector<sim::BarnWorld>& worlds,
                                const planning::Planner& planner, const ClosedLoopConfig& config,
                                uint64_t first_seed, int seeds, int threads,
                                const ProgressFn& progress) {
  const int total = static_cast<int>(worlds.size()) * std::max(seeds, 0);
  std::vector<RunRecord> records(static_cast<size_t>(total));
  if (total == 0) return records;
  std::atomic<int> next{0};
  struct Done {
    absl::Mutex mutex;
    int runs ABSL_GUARDED_BY(mutex) = 0;  // finished; 'progress' is called under the lock
  } done;
  auto work = [&] {
    for (int job = next.fetch_add(1); job < total; job = next.fetch_add(1)) {
      const sim::BarnWorld& world = worlds[static_cast<size_t>(job / seeds)];
      const uint64_t seed = first_seed + static_cast<uint64_t>(job % seeds);
      RunRecord& record = records[static_cast<size_t>(job)];
      record = RunClosedLoop(world, planner, config, seed);
      absl::MutexLock lock(&done.mutex);
      ++done.runs;
      if (progress) progress(done.runs, total, record);
    }
  };
  const int workers = std::clamp(threads, 1, total);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(workers - 1));
  for (int k = 1; k < workers; ++k) pool.emplace_back(work);
  work();  // the calling thread is one of the workers
  for (std::thread& t : pool) t.join();
  return records;
}

}  // namespace mirage::eval
