// Per-cycle compute of each planning pipeline on realistic inputs: scans simulated in a BARN
// world (world 151, 720 beams, 30 m) at poses along its reference path, with that path as the
// global path. Each benchmark cycles through the inputs and reports the per-cycle p50 and p99
// (microseconds) beside Google Benchmark's mean.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/common/percentile.h"
#include "core/common/rng.h"
#include "core/planning/planner_factory.h"
#include "core/remote/onboard_check.h"
#include "core/remote/plan_ahead.h"
#include "core/remote/prediction.h"
#include "core/sim/barn_paths.h"
#include "core/sim/barn_world.h"
#include "core/sim/lidar_simulator.h"
#include "proto/convert/model_file.h"

namespace mirage::bench {
namespace {

// Inputs along the reference path of a BARN world: robot on the path, facing along it.
const std::vector<planning::PlanInput>& Inputs() {
  static const std::vector<planning::PlanInput> inputs = [] {
    std::vector<planning::PlanInput> out;
    const std::string file = sim::BarnWorldFile(sim::DefaultBarnDir(), 151);
    absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(file, sim::WallsBeside(file));
    if (!world.ok()) {
      std::fprintf(stderr, "%s\n", std::string(world.status().message()).c_str());
      std::exit(1);
    }
    std::vector<geometry::Vec2> path{world->start.Position()};
    for (const auto& [r, c] : world->path) path.push_back(world->CellCentre(r, c));
    path.push_back(world->goal);
    const sim::LidarSimulator lidar(geometry::LidarSpec::Ust10lx(30.0), 0.001);
    common::Rng rng(1);
    for (size_t i = 1; i + 1 < path.size(); ++i) {
      const geometry::Vec2 d = path[i + 1] - path[i - 1];
      const geometry::Pose2 pose{path[i].x, path[i].y, std::atan2(d.y, d.x)};
      planning::PlanInput in;
      in.scan.layout = lidar.spec();
      lidar.Scan(pose, world->obstacles, rng, &in.scan.ranges);
      in.goal = pose.InverseTransform(world->goal);
      in.velocity = {0.5, 0.0};
      for (size_t k = i; k < path.size(); ++k) {
        in.global_path.push_back(pose.InverseTransform(path[k]));
      }
      out.push_back(std::move(in));
    }
    return out;
  }();
  return inputs;
}

std::shared_ptr<const nn::Model> Model(const std::string& name) {
  absl::StatusOr<nn::Model> m =
      proto_convert::ReadModelFile(std::string(MIRAGE_SOURCE_DIR) + "/models/" + name + ".model");
  if (!m.ok()) {
    std::fprintf(stderr, "%s\n", std::string(m.status().message()).c_str());
    std::exit(1);
  }
  return std::make_shared<const nn::Model>(*std::move(m));
}

// Times 'plan(k)' for k cycling over 'count' inputs; records the per-cycle p50 and p99. 'plan'
// returns a status (an error ends the benchmark with it).
template <typename Plan>
void TimeCycles(benchmark::State& state, size_t count, Plan plan) {
  std::vector<double> us;
  size_t k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const absl::Status st = plan(k);
    const auto t1 = std::chrono::steady_clock::now();
    if (!st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      return;
    }
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    k = (k + 1) % count;
  }
  state.counters["p50_us"] = common::Percentile(&us, 50);
  state.counters["p99_us"] = common::Percentile(&us, 99);
  state.SetItemsProcessed(state.iterations());
}

void RunCycles(benchmark::State& state, const planning::Planner& planner, bool with_path) {
  std::vector<planning::PlanInput> local = Inputs();
  if (!with_path) {
    for (planning::PlanInput& in : local) in.global_path.clear();
  }
  TimeCycles(state, local.size(), [&](size_t k) {
    absl::StatusOr<planning::PlanOutput> out = planner.Plan(local[k]);
    benchmark::DoNotOptimize(out);
    return out.status();
  });
}

void BM_HlsdSober(benchmark::State& state) {
  auto p = planning::MakeModelPlanner(Model("hlsd-1.0"), {});
  RunCycles(state, **p, true);
}
BENCHMARK(BM_HlsdSober);

void BM_HlsdWithSafety(benchmark::State& state) {
  planning::PlannerConfig config;
  config.hlsd.safety = true;
  auto p = planning::MakeModelPlanner(Model("hlsd-1.0"), config);
  RunCycles(state, **p, true);
}
BENCHMARK(BM_HlsdWithSafety);

// The full LfH pipeline with the global path: smoothing, runtime hallucination, network, turn
// in place, speed modulation against the real scan, recovery.
void BM_LfhFullPipeline(benchmark::State& state) {
  auto p = planning::MakeModelPlanner(Model("lfh-0.4"), {});
  RunCycles(state, **p, true);
}
BENCHMARK(BM_LfhFullPipeline);

// The same without a global path: LfH plans its own on a 6 m grid from the scan.
void BM_LfhPlansLocally(benchmark::State& state) {
  auto p = planning::MakeModelPlanner(Model("lfh-0.4"), {});
  RunCycles(state, **p, false);
}
BENCHMARK(BM_LfhPlansLocally);

void BM_Dwa(benchmark::State& state) {
  auto p = planning::MakeDwaPlanner({});
  RunCycles(state, **p, true);
}
BENCHMARK(BM_Dwa);

// Planning across a link (docs/remote_planning.md): the robot 0.15 m on and turned 0.1 rad by
// the time the answer applies (two 50 ms periods in flight), a 10-step horizon.
remote::Lookahead TwoPeriodsAhead() {
  remote::Lookahead a;
  a.in_flight = {{{1.5, 1.0}, 0.05}, {{1.5, 1.0}, 0.05}};
  a.steps = 10;
  a.period_s = 0.05;
  return a;
}

void RunAhead(benchmark::State& state, const planning::Planner& planner) {
  const std::vector<planning::PlanInput>& inputs = Inputs();
  const remote::Lookahead ahead = TwoPeriodsAhead();
  TimeCycles(state, inputs.size(), [&](size_t k) {
    absl::StatusOr<remote::PlanAheadOutput> out = remote::PlanAhead(planner, inputs[k], ahead);
    benchmark::DoNotOptimize(out);
    return out.status();
  });
}

void BM_PlanAheadHlsdSober(benchmark::State& state) {
  auto p = planning::MakeModelPlanner(Model("hlsd-1.0"), {});
  RunAhead(state, **p);
}
BENCHMARK(BM_PlanAheadHlsdSober);

void BM_PlanAheadLfh(benchmark::State& state) {
  auto p = planning::MakeModelPlanner(Model("lfh-1.0"), {});
  RunAhead(state, **p);
}
BENCHMARK(BM_PlanAheadLfh);

// One scan moved to the predicted pose (the server does one per horizon step).
void BM_MoveScan(benchmark::State& state) {
  const std::vector<planning::PlanInput>& inputs = Inputs();
  const geometry::Pose2 to{0.15, 0.01, 0.1};
  size_t k = 0;
  for (auto _ : state) {
    planning::Scan moved = remote::MoveScan(inputs[k].scan, to);
    benchmark::DoNotOptimize(moved);
    k = (k + 1) % inputs.size();
  }
}
BENCHMARK(BM_MoveScan);

// The robot's own check of one command (1 m/s, turning) against a BARN scan, robot at 1 m/s.
void BM_OnboardCheck(benchmark::State& state) {
  const std::vector<planning::PlanInput>& inputs = Inputs();
  const planning::SafetyConfig config = remote::OnboardCheckConfig();
  const remote::Motion motion{{1.0, 0.0}, robot::Limits{}, 0.05};
  size_t k = 0;
  for (auto _ : state) {
    remote::Checked c = remote::CheckCommand(config, inputs[k].scan, motion, {1.0, 0.3});
    benchmark::DoNotOptimize(c);
    k = (k + 1) % inputs.size();
  }
}
BENCHMARK(BM_OnboardCheck);

}  // namespace
}  // namespace mirage::bench

BENCHMARK_MAIN();
