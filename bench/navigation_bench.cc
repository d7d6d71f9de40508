// The robot-side navigation per control cycle: scan integration, global planning on the full
// 400 x 400 window, and the whole Navigator::Update, in BARN worlds with the simulated UST-10LX.
// The BARN data come from sim::DefaultBarnDir() (data/barn, or $MIRAGE_BARN_DIR).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/navigation/grid_planner.h"
#include "core/navigation/navigator.h"
#include "core/navigation/occupancy_grid.h"
#include "core/sim/barn_paths.h"
#include "core/sim/barn_world.h"
#include "core/sim/lidar_simulator.h"

namespace mirage::navigation {
namespace {

using geometry::LidarSpec;
using geometry::Pose2;
using geometry::Vec2;

sim::BarnWorld LoadWorld(int index) {
  const std::string file = sim::BarnWorldFile(sim::DefaultBarnDir(), index);
  absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(file, sim::WallsBeside(file));
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", std::string(world.status().message()).c_str());
    std::exit(1);
  }
  return *std::move(world);
}

// A robot that follows the navigator's path at 1 m/s through a world: the poses and scans of
// every cycle, recorded once so the benchmarks replay the same inputs.
struct Recording {
  sim::BarnWorld world;
  LidarSpec spec = LidarSpec::Ust10lx(30.0);
  std::vector<Pose2> poses;
  std::vector<std::vector<float>> scans;
};

Pose2 AdvanceAlong(const std::vector<Vec2>& path, double distance, const Pose2& pose) {
  double left = distance;
  for (size_t i = 1; i < path.size(); ++i) {
    const Vec2 d = path[i] - path[i - 1];
    const double len = d.Norm();
    if (len <= 0.0) continue;
    if (left <= len || i + 1 == path.size()) {
      const Vec2 p = path[i - 1] + d * (std::min(left, len) / len);
      return {p.x, p.y, std::atan2(d.y, d.x)};
    }
    left -= len;
  }
  return pose;
}

const Recording& Record(int index) {
  static Recording* recordings[300] = {};
  if (recordings[index] != nullptr) return *recordings[index];
  auto* rec = new Recording;
  rec->world = LoadWorld(index);
  const sim::LidarSimulator lidar(rec->spec, 0.001);
  common::Rng rng(static_cast<uint64_t>(index));
  Navigator navigator{NavigatorConfig{}};
  navigator.SetGoal(rec->world.goal);
  Pose2 pose = rec->world.start;
  std::vector<float> ranges;
  for (int k = 0; k < 1000; ++k) {
    lidar.Scan(pose, rec->world.obstacles, rng, &ranges);
    rec->poses.push_back(pose);
    rec->scans.push_back(ranges);
    const NavigationStatus& status = navigator.Update(0.05 * k, pose, rec->spec, ranges.data());
    if (status.goal_reached) break;
    pose = AdvanceAlong(navigator.path(), 0.05, pose);
  }
  recordings[index] = rec;
  return *rec;
}

constexpr int kWorld = 151;  // mid-difficulty (indices divisible by 3 are held back)

// One 720-beam scan from the middle of the drive (in the field) into a warm grid.
void BM_Integrate(benchmark::State& state) {
  const Recording& rec = Record(static_cast<int>(state.range(0)));
  const size_t k = rec.poses.size() / 2;
  OccupancyGrid grid{GridConfig{}};
  for (size_t j = 0; j <= k; ++j) grid.Integrate(rec.poses[j], rec.spec, rec.scans[j].data());
  for (auto _ : state) {
    grid.Integrate(rec.poses[k], rec.spec, rec.scans[k].data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Integrate)->Arg(kWorld)->Arg(1)->Arg(298)->Unit(benchmark::kMicrosecond);

// Every scan of the drive in turn (one per iteration): the average over open and cluttered
// views.
void BM_IntegrateDrive(benchmark::State& state) {
  const Recording& rec = Record(static_cast<int>(state.range(0)));
  OccupancyGrid grid{GridConfig{}};
  size_t k = 0;
  for (auto _ : state) {
    grid.Integrate(rec.poses[k], rec.spec, rec.scans[k].data());
    benchmark::ClobberMemory();
    if (++k == rec.poses.size()) k = 0;
  }
}
BENCHMARK(BM_IntegrateDrive)->Arg(kWorld)->Arg(1)->Arg(298)->Unit(benchmark::kMicrosecond);

// Start to goal on the full 400 x 400 window holding the map of a whole drive through the world
// (every cylinder the robot saw); the goal is 10 m away, inside the window.
void BM_Plan(benchmark::State& state) {
  const Recording& rec = Record(static_cast<int>(state.range(0)));
  OccupancyGrid grid{GridConfig{}};
  grid.Recentre(rec.world.start.Position() + (rec.world.goal - rec.world.start.Position()) * 0.5);
  for (size_t j = 0; j < rec.poses.size(); ++j) {
    grid.Integrate(rec.poses[j], rec.spec, rec.scans[j].data());
  }
  GridPlanner planner{GridPlannerConfig{}};
  std::vector<Vec2> path;
  for (auto _ : state) {
    const absl::Status status =
        planner.Plan(grid, rec.world.start.Position(), rec.world.goal, &path);
    if (!status.ok()) state.SkipWithError(std::string(status.message()).c_str());
    benchmark::DoNotOptimize(path.data());
  }
  state.counters["path_points"] = static_cast<double>(path.size());
}
BENCHMARK(BM_Plan)->Arg(kWorld)->Arg(1)->Arg(298)->Unit(benchmark::kMicrosecond);

// Whole control cycles: the recorded drive replayed through a navigator (integration, progress,
// block checks every cycle, replanning at 2 Hz), one Update per iteration, restarting the goal
// at the end of the drive.
void BM_NavigatorUpdate(benchmark::State& state) {
  const Recording& rec = Record(static_cast<int>(state.range(0)));
  Navigator navigator{NavigatorConfig{}};
  navigator.SetGoal(rec.world.goal);
  size_t k = 0;
  double t = 0.0;
  for (auto _ : state) {
    const NavigationStatus& status =
        navigator.Update(t, rec.poses[k], rec.spec, rec.scans[k].data());
    benchmark::DoNotOptimize(status.path.data());
    t += 0.05;
    if (++k == rec.poses.size()) {
      k = 0;
      navigator.SetGoal(rec.world.goal);
    }
  }
  state.counters["cycles_per_drive"] = static_cast<double>(rec.poses.size());
}
BENCHMARK(BM_NavigatorUpdate)->Arg(kWorld)->Arg(1)->Arg(298)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mirage::navigation

BENCHMARK_MAIN();
