#ifndef MIRAGE_BENCH_BENCH_PLANS_H_
#define MIRAGE_BENCH_BENCH_PLANS_H_

#include <string>
#include <vector>

#include "core/data/exploration.h"
#include "core/hallucination/plan_window.h"

namespace mirage::bench {

// Plans of real exploration: every 10th record of 120 s of the named data set (seed 1), so a
// benchmark sees the same mix of straight runs, turns and slow spins as `mirage hallucinate`.
inline std::vector<hallucination::Plan> ExplorationPlans(const std::string& dataset) {
  data::ExplorationConfig config = *data::ExplorationPreset(dataset);
  config.duration_s = 120.0;
  const data::RecordedRun run = *data::Explore(config, 1);
  std::vector<hallucination::Plan> plans;
  for (size_t i = 0; i < run.records.size(); i += 10) {
    if (auto plan = hallucination::ExtractPlan(run, i, hallucination::PlanConfig{})) {
      plans.push_back(*std::move(plan));
    }
  }
  return plans;
}

}  // namespace mirage::bench

#endif  // MIRAGE_BENCH_BENCH_PLANS_H_
