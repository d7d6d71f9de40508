// Closed-loop tests of the DWA baseline: episodes in the simulator, on a synthetic cylinder
// field and on BARN worlds; the tuning driver over BARN.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/common/rng.h"
#include "core/planning/dwa_planner.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "tests/core/planning/dwa_test_inputs.h"
#include "tests/support/barn_dir.h"

namespace mirage::planning {
namespace {

using geometry::Vec2;
using testing::Lidar;
using testing::StraightPath;

// What the planner gets beside the goal: nothing, a straight line to the goal, or the world's
// reference A* path (BarnWorld::path through cell centres, from the start to the goal).
enum class LocalGoalSource { kGoalOnly, kStraightPath, kReferencePath };

// The planner as an episode controller: the world-frame observation becomes a robot-frame
// PlanInput. Counts Plan() failures and records compute times.
struct PlannerController {
  const Planner* planner = nullptr;
  geometry::LidarSpec lidar;
  LocalGoalSource source = LocalGoalSource::kStraightPath;
  std::vector<Vec2> reference;               // world frame, for kReferencePath
  std::vector<PlanInput>* record = nullptr;  // when set, every input is appended
  int errors = 0;
  std::vector<double> compute_us;

  robot::Twist operator()(const sim::Observation& obs) {
    PlanInput input;
    input.scan.layout = lidar;
    input.scan.ranges = obs.ranges;
    input.goal = obs.pose.InverseTransform(obs.goal);
    input.velocity = obs.velocity;
    if (source == LocalGoalSource::kStraightPath) input.global_path = StraightPath(input.goal);
    if (source == LocalGoalSource::kReferencePath) {
      for (const Vec2& p : reference) input.global_path.push_back(obs.pose.InverseTransform(p));
    }
    if (record != nullptr) record->push_back(input);
    absl::StatusOr<PlanOutput> out = planner->Plan(input);
    if (!out.ok()) {
      ++errors;
      return {};
    }
    compute_us.push_back(out->diagnostics.compute_us);
    return out->cmd;
  }
};

sim::EpisodeResult Drive(const sim::BarnWorld& world, const Planner& planner,
                         LocalGoalSource source, PlannerController* stats = nullptr,
                         uint64_t seed = 1) {
  sim::EpisodeConfig episode;
  episode.seed = seed;
  PlannerController local;
  PlannerController& c = stats != nullptr ? *stats : local;
  c.planner = &planner;
  c.lidar = episode.lidar;
  c.source = source;
  c.reference.clear();
  if (source == LocalGoalSource::kReferencePath) {
    c.reference.push_back(world.start.Position());
    for (const auto& [row, col] : world.path) c.reference.push_back(world.CellCentre(row, col));
    c.reference.push_back(world.goal);
  }
  sim::EpisodeResult r =
      sim::RunEpisode(world, episode, [&c](const sim::Observation& obs) { return c(obs); });
  EXPECT_EQ(c.errors, 0);
  return r;
}

absl::StatusOr<sim::BarnWorld> Barn(int index) {
  const std::string dir = testing::BarnDir();
  return sim::LoadBarnWorld(absl::StrFormat("%s/worlds/world_%03d.txt", dir, index),
                            dir + "/containment_walls.txt");
}

TEST(DwaClosedLoopTest, CrossesASimpleCylinderField) {
  sim::BarnWorld world;
  world.start = {0.0, 0.0, 0.0};
  world.goal = {9.0, 0.0};
  world.goal_tolerance = 0.5;
  world.time_limit = 60.0;
  world.optimal_time_official = 4.5;
  common::Rng rng(7);
  for (double x = 2.0; x <= 6.5; x += 0.9) {
    for (double y = -3.0; y <= 3.0; y += 0.9) {
      world.obstacles.push_back({{x + rng.Uniform(-0.2, 0.2), y + rng.Uniform(-0.2, 0.2)}, 0.075});
    }
  }
  const DwaPlanner planner(DwaConfig{}, Lidar());
  for (LocalGoalSource source : {LocalGoalSource::kGoalOnly, LocalGoalSource::kStraightPath}) {
    const sim::EpisodeResult r = Drive(world, planner, source);
    EXPECT_TRUE(r.success) << "collision " << r.collision << " timeout " << r.timeout;
    EXPECT_LT(r.time, 15.0);
  }
}

// A few BARN worlds across the difficulty range that the defaults pass with a straight-line
// path to the goal (the tuning set's successes; see DISABLED_TuneOnBarn).
TEST(DwaClosedLoopTest, ReachesTheGoalInBarnWorlds) {
  const DwaPlanner planner(DwaConfig{}, Lidar());
  for (int index : {1, 46, 106, 181}) {
    absl::StatusOr<sim::BarnWorld> world = Barn(index);
    ASSERT_TRUE(world.ok()) << world.status();
    PlannerController stats;
    const sim::EpisodeResult r = Drive(*world, planner, LocalGoalSource::kStraightPath, &stats);
    EXPECT_TRUE(r.success) << "world " << index << " collision " << r.collision << " timeout "
                           << r.timeout;
    EXPECT_FALSE(r.collision) << "world " << index;
  }
}

// Plan() time on the inputs of a run through BARN world 106 (reference path): each input is
// planned 5 times and its fastest time kept, so that preemption on a shared machine does not
// count. The bound is loose; the figures are printed.
TEST(DwaClosedLoopTest, PlanTimeInBarn) {
  absl::StatusOr<sim::BarnWorld> world = Barn(106);
  ASSERT_TRUE(world.ok()) << world.status();
  const DwaPlanner planner(DwaConfig{}, Lidar());
  std::vector<PlanInput> inputs;
  PlannerController stats;
  stats.record = &inputs;
  Drive(*world, planner, LocalGoalSource::kReferencePath, &stats);
  ASSERT_GT(inputs.size(), 50u);
  std::vector<double> t;
  for (const PlanInput& input : inputs) {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 5; ++k) best = std::min(best, planner.Plan(input)->diagnostics.compute_us);
    t.push_back(best);
  }
  std::sort(t.begin(), t.end());
  double mean = 0.0;
  for (double x : t) mean += x / static_cast<double>(t.size());
  std::printf(
      "Plan() on %zu inputs from world 106: mean %.0f us, p50 %.0f us, p90 %.0f us, "
      "p99 %.0f us, max %.0f us\n",
      t.size(), mean, t[t.size() / 2], t[t.size() * 9 / 10], t[t.size() * 99 / 100], t.back());
  EXPECT_LT(t[t.size() / 2], 5000.0);
}

// Tuning driver (not run by default): success over 20 BARN worlds spread over 1..299 (none
// divisible by 3) with a straight-line path, the goal only or the reference path. Settings come
// from $MIRAGE_DWA_TUNE as "key=value,..." over the DwaConfig fields below, e.g.
//   MIRAGE_DWA_TUNE="max_speed=1.0,clearance_weight=2" dwa_closed_loop_test
//     --gtest_also_run_disabled_tests --gtest_filter='*TuneOnBarn*'
// $MIRAGE_DWA_WORLDS="all" runs all 200 shipped worlds instead ("16,76": those);
// $MIRAGE_DWA_SOURCE="goal" the goal only, "ref" the world's reference A* path; $MIRAGE_DWA_SEEDS=N
// runs N noise seeds.
TEST(DwaClosedLoopTest, DISABLED_TuneOnBarn) {
  DwaConfig config;
  const std::map<std::string, double*> fields = {
      {"max_speed", &config.max_speed},
      {"min_speed", &config.min_speed},
      {"sim_time", &config.sim_time},
      {"sim_step", &config.sim_step},
      {"sim_granularity", &config.sim_granularity},
      {"padding", &config.footprint.padding},
      {"heading_weight", &config.heading_weight},
      {"clearance_weight", &config.clearance_weight},
      {"velocity_weight", &config.velocity_weight},
      {"path_weight", &config.path_weight},
      {"forward_point_distance", &config.forward_point_distance},
      {"clearance_cap", &config.clearance_cap},
      {"local_goal_distance", &config.local_goal_distance},
      {"goal_tolerance", &config.goal_tolerance},
      {"recovery_w", &config.recovery_w},
      {"link_distance", &config.link_distance},
      {"grid_resolution", &config.grid_resolution},
  };
  if (const char* env = std::getenv("MIRAGE_DWA_TUNE"); env != nullptr) {
    for (absl::string_view kv : absl::StrSplit(env, ',', absl::SkipEmpty())) {
      std::vector<std::string> parts = absl::StrSplit(kv, '=');
      ASSERT_EQ(parts.size(), 2u) << kv;
      double value;
      ASSERT_TRUE(absl::SimpleAtod(parts[1], &value)) << kv;
      if (auto it = fields.find(parts[0]); it != fields.end()) {
        *it->second = value;
      } else if (parts[0] == "v_samples") {
        config.v_samples = static_cast<int>(value);
      } else if (parts[0] == "w_samples") {
        config.w_samples = static_cast<int>(value);
      } else if (parts[0] == "normalization") {  // 0: min-max, 1: sum
        config.normalization = value > 0.5 ? DwaNormalization::kSum : DwaNormalization::kMinMax;
      } else {
        FAIL() << "unknown key " << parts[0];
      }
    }
  }
  ASSERT_TRUE(config.Validate().ok()) << config.Validate();
  const char* source_env = std::getenv("MIRAGE_DWA_SOURCE");
  const std::string source_name = source_env != nullptr ? source_env : "line";
  const LocalGoalSource source = source_name == "goal"  ? LocalGoalSource::kGoalOnly
                                 : source_name == "ref" ? LocalGoalSource::kReferencePath
                                                        : LocalGoalSource::kStraightPath;
  std::vector<int> worlds;
  const char* worlds_env = std::getenv("MIRAGE_DWA_WORLDS");
  if (worlds_env != nullptr && std::string(worlds_env) == "all") {
    for (int i = 1; i < 300; ++i) {
      if (i % 3 != 0) worlds.push_back(i);
    }
  } else if (worlds_env != nullptr) {
    for (absl::string_view w : absl::StrSplit(worlds_env, ',', absl::SkipEmpty())) {
      int index;
      ASSERT_TRUE(absl::SimpleAtoi(w, &index)) << w;
      worlds.push_back(index);
    }
  } else {
    for (int i = 1; i < 300; i += 15) worlds.push_back(i);  // 1, 16, ..., 286
  }
  const DwaPlanner planner(config, Lidar());
  int successes = 0, collisions = 0, timeouts = 0;
  double score = 0.0, time = 0.0;
  std::vector<double> all_us;
  std::string failed;
  const char* seeds_env = std::getenv("MIRAGE_DWA_SEEDS");
  const int seeds = seeds_env != nullptr ? std::max(1, std::atoi(seeds_env)) : 1;
  int runs = 0;
  for (int index : worlds) {
    absl::StatusOr<sim::BarnWorld> world = Barn(index);
    ASSERT_TRUE(world.ok()) << world.status();
    for (int seed = 1; seed <= seeds; ++seed) {
      PlannerController stats;
      const sim::EpisodeResult r = Drive(*world, planner, source, &stats, seed);
      ++runs;
      successes += r.success;
      collisions += r.collision;
      timeouts += r.timeout;
      score += r.score;
      if (r.success) time += r.time;
      if (!r.success) absl::StrAppend(&failed, " ", index, r.collision ? "c" : "t");
      if (r.collision) {
        const sim::TrajectoryPoint& e = r.trajectory.back();
        std::printf("collision in world %d (seed %d) at t %.2f s, pose %.3f %.3f %.3f\n", index,
                    seed, e.t, e.x, e.y, e.yaw);
      }
      all_us.insert(all_us.end(), stats.compute_us.begin(), stats.compute_us.end());
    }
  }
  std::sort(all_us.begin(), all_us.end());
  std::printf(
      "TUNE %s %s: success %d/%d collisions %d timeouts %d mean score %.4f mean time(success) "
      "%.2f s plan p50 %.0f us p99 %.0f us failed:%s\n",
      source_name.c_str(),
      std::getenv("MIRAGE_DWA_TUNE") ? std::getenv("MIRAGE_DWA_TUNE") : "defaults", successes, runs,
      collisions, timeouts, score / runs, successes > 0 ? time / successes : 0.0,
      all_us[all_us.size() / 2], all_us[all_us.size() * 99 / 100], failed.c_str());
}

}  // namespace
}  // namespace mirage::planning
