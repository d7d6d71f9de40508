// Hallucinated 720-beam scans per second on one core, for both techniques, on plans from real
// exploration runs. items_per_second is scans per second.
#include <benchmark/benchmark.h>

#include "bench/bench_plans.h"
#include "core/common/rng.h"
#include "core/data/run_file.h"
#include "core/hallucination/hallucinator.h"

namespace mirage::bench {
namespace {

hallucination::HallucinationConfig Config(data::Technique technique) {
  hallucination::HallucinationConfig c;
  c.technique = technique;
  return c;
}

const std::vector<hallucination::Plan>& Plans(int dataset) {
  static const auto* d04 = new std::vector<hallucination::Plan>(ExplorationPlans("d0.4"));
  static const auto* d10 = new std::vector<hallucination::Plan>(ExplorationPlans("d1.0"));
  return dataset == 0 ? *d04 : *d10;
}

const char* DatasetName(int dataset) { return dataset == 0 ? "d0.4" : "d1.0"; }

// Plan extraction from a recorded run (part of every sample's cost).
void BM_ExtractPlan(benchmark::State& state) {
  data::ExplorationConfig config = data::ExplorationPresetD04();
  config.duration_s = 60.0;
  const data::RecordedRun run = *data::Explore(config, 1);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hallucination::ExtractPlan(run, i, hallucination::PlanConfig{}));
    i = (i + 7) % 2500;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExtractPlan);

// LfH: swept footprint + exact exit ranges for 720 beams.
void BM_MostConstrainedScan(benchmark::State& state) {
  const auto& plans = Plans(static_cast<int>(state.range(0)));
  hallucination::Hallucinator h(Config(data::Technique::kMostConstrained));
  hallucination::HallucinatedScan scan;
  size_t i = 0;
  for (auto _ : state) {
    h.MostConstrained(plans[i++ % plans.size()], &scan);
    benchmark::DoNotOptimize(scan.exits.exit.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(DatasetName(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MostConstrainedScan)->Arg(0)->Arg(1);

// HLSD: swept footprint, minimal set, min/max envelope and range(1) sampled scans per plan;
// items are sampled scans, so range(1) = 1 is the cost of one scan from scratch.
void BM_MinimalScans(benchmark::State& state) {
  const auto& plans = Plans(static_cast<int>(state.range(0)));
  const int per_plan = static_cast<int>(state.range(1));
  hallucination::Hallucinator h(Config(data::Technique::kMinimal));
  hallucination::HallucinatedScan scan;
  std::vector<float> out(720 * static_cast<size_t>(per_plan));
  common::Rng rng(1);
  size_t i = 0;
  for (auto _ : state) {
    const hallucination::Plan& plan = plans[i++ % plans.size()];
    h.Minimal(plan, &scan);
    h.SampleScans(scan, plan.velocity, per_plan, rng, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * per_plan);
  state.SetLabel(DatasetName(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MinimalScans)->Args({0, 1})->Args({1, 1})->Args({0, 4})->Args({1, 4});

// The augmentation alone: one sampled scan from a ready envelope.
void BM_SampleScan(benchmark::State& state) {
  const auto& plans = Plans(0);
  hallucination::Hallucinator h(Config(data::Technique::kMinimal));
  hallucination::HallucinatedScan scan;
  h.Minimal(plans[plans.size() / 2], &scan);
  std::vector<float> out(720);
  common::Rng rng(1);
  for (auto _ : state) {
    h.SampleScans(scan, {0.4, 0.0}, 1, rng, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SampleScan);

}  // namespace
}  // namespace mirage::bench

BENCHMARK_MAIN();
