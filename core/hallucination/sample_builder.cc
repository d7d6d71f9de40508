#include "core/hallucination/sample_builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/rng.h"
#include "core/hallucination/hallucinator.h"

namespace mirage::hallucination {
namespace {

// Room for 'count' samples of 'beams' ranges in every column.
void Reserve(data::SampleSet* set, size_t count, int beams) {
  set->ranges.reserve(count * beams);
  set->goal.reserve(2 * count);
  set->velocity.reserve(2 * count);
  set->action.reserve(2 * count);
  set->source.reserve(count);
  set->flipped.reserve(count);
}

// Appends one sample (scan + the plan's goal, velocity and action) to 'set'.
void AppendSample(const float* scan, const Plan& plan, geometry::Vec2 goal, uint32_t source,
                  data::SampleSet* set) {
  set->ranges.insert(set->ranges.end(), scan, scan + set->lidar.beams);
  set->goal.push_back(static_cast<float>(goal.x));
  set->goal.push_back(static_cast<float>(goal.y));
  set->velocity.push_back(static_cast<float>(plan.velocity.v));
  set->velocity.push_back(static_cast<float>(plan.velocity.w));
  set->action.push_back(static_cast<float>(plan.action.v));
  set->action.push_back(static_cast<float>(plan.action.w));
  set->source.push_back(source);
  set->flipped.push_back(0);
}

// Builds the samples of candidate records [begin, end) of 'indices' into 'out'.
void BuildRange(const data::RecordedRun& run, const HallucinationConfig& config, uint64_t seed,
                const std::vector<size_t>& indices, size_t begin, size_t end,
                std::atomic<size_t>* done, data::SampleSet* out) {
  Hallucinator hallucinator(config);
  HallucinatedScan scan;
  const int beams = config.lidar.beams;
  const bool minimal = config.technique == data::Technique::kMinimal;
  std::vector<float> sampled(static_cast<size_t>(beams) * config.scans_per_sample);
  const size_t per_record = (minimal ? config.scans_per_sample : 1) * (config.flip ? 2 : 1);
  Reserve(out, (end - begin) * per_record, beams);
  for (size_t k = begin; k < end; ++k, done->fetch_add(1, std::memory_order_relaxed)) {
    const size_t index = indices[k];
    const std::optional<Plan> plan = ExtractPlan(run, index, config.plan);
    if (!plan) continue;
    const geometry::Vec2 goal = LocalGoal(*plan, config.local_goal_distance_m);
    const auto source = static_cast<uint32_t>(index);
    if (!minimal) {
      hallucinator.MostConstrained(*plan, &scan);
      AppendSample(scan.exits.exit.data(), *plan, goal, source, out);
      if (config.flip) AppendFlipped(out, out->size() - 1);
      continue;
    }
    hallucinator.Minimal(*plan, &scan);
    common::Rng rng(common::Rng::DeriveSeed(seed, index));
    hallucinator.SampleScans(scan, plan->velocity, config.scans_per_sample, rng, sampled.data());
    for (int j = 0; j < config.scans_per_sample; ++j) {
      AppendSample(sampled.data() + static_cast<size_t>(j) * beams, *plan, goal, source, out);
      if (config.flip) AppendFlipped(out, out->size() - 1);
    }
  }
}

void Append(const data::SampleSet& part, data::SampleSet* all) {
  auto cat = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
  cat(all->ranges, part.ranges);
  cat(all->goal, part.goal);
  cat(all->velocity, part.velocity);
  cat(all->action, part.action);
  cat(all->source, part.source);
  cat(all->flipped, part.flipped);
}

}  // namespace

void AppendFlipped(data::SampleSet* set, size_t i) {
  const int beams = set->lidar.beams;
  const size_t at = set->ranges.size();
  set->ranges.resize(at + beams);
  const float* src = set->ranges.data() + i * beams;
  float* dst = set->ranges.data() + at;
  for (int b = 0; b < beams; ++b) dst[b] = src[beams - 1 - b];
  auto mirror = [i](std::vector<float>& v) {
    v.push_back(v[2 * i]);
    v.push_back(-v[2 * i + 1]);
  };
  mirror(set->goal);
  mirror(set->velocity);
  mirror(set->action);
  set->source.push_back(set->source[i]);
  set->flipped.push_back(set->flipped[i] ? 0 : 1);
}

absl::StatusOr<data::SampleSet> BuildSamples(const data::RecordedRun& run,
                                             const HallucinationConfig& config, uint64_t seed,
                                             int threads, const ProgressFn& progress) {
  if (absl::Status s = config.Validate(); !s.ok()) return s;
  std::vector<size_t> indices;
  for (size_t i = 0; i < run.records.size(); i += config.sample_stride) indices.push_back(i);

  threads = std::clamp(threads, 1, 64);
  std::vector<data::SampleSet> parts(threads);
  std::atomic<size_t> done{0};
  std::vector<std::thread> workers;
  const size_t chunk = (indices.size() + threads - 1) / threads;
  for (int t = 0; t < threads; ++t) {
    parts[t].lidar = config.lidar;
    const size_t begin = std::min(indices.size(), t * chunk);
    const size_t end = std::min(indices.size(), begin + chunk);
    workers.emplace_back(BuildRange, std::cref(run), std::cref(config), seed, std::cref(indices),
                         begin, end, &done, &parts[t]);
  }
  if (progress) {
    while (done.load() < indices.size()) {
      progress(done.load(), indices.size());
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  for (std::thread& w : workers) w.join();
  if (progress) progress(indices.size(), indices.size());

  data::SampleSet set;
  set.technique = config.technique;
  set.lidar = config.lidar;
  set.provenance =
      absl::StrCat("run dataset=", run.dataset, " run_seed=", run.seed,
                   " records=", run.records.size(), " | ", config.Describe(), " | seed=", seed);
  size_t total = 0;
  for (const data::SampleSet& part : parts) total += part.size();
  Reserve(&set, total, config.lidar.beams);
  for (data::SampleSet& part : parts) {
    Append(part, &set);
    part = data::SampleSet{};  // release each part as soon as it is copied
  }
  if (set.size() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the run (", run.records.size(), " records) is shorter than one plan horizon (",
        config.plan.horizon_s, " s or ", config.plan.horizon_length_m, " m): no samples"));
  }
  return set;
}

}  // namespace mirage::hallucination
