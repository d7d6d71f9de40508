#include "core/planning/hlsd_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "core/planning/planner_state.h"
#include "core/planning/safety_check.h"
#include "tests/support/shipped_models.h"

namespace mirage::planning {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

std::shared_ptr<const nn::Model> LoadModel(const std::string& name) {
  return testing::LoadShippedModel(name);
}

PlanInput OpenField(geometry::Vec2 goal) {
  PlanInput in;
  in.scan.layout = geometry::LidarSpec::Ust10lx(30.0);
  in.scan.ranges.assign(720, kInf);
  in.goal = goal;
  in.velocity = {0.5, 0.0};
  return in;
}

// A wall across the way at x = d (robot frame).
void AddWall(PlanInput* in, double d) {
  for (int i = 0; i < in->scan.layout.beams; ++i) {
    const double c = std::cos(in->scan.layout.BeamAngle(i));
    if (c > 1e-3 && d / c < in->scan.ranges[i]) in->scan.ranges[i] = static_cast<float>(d / c);
  }
}

// A wall along the way on the left at y = d (robot frame).
void AddLeftWall(PlanInput* in, double d) {
  for (int i = 0; i < in->scan.layout.beams; ++i) {
    const double s = std::sin(in->scan.layout.BeamAngle(i));
    if (s > 1e-3 && d / s < in->scan.ranges[i]) in->scan.ranges[i] = static_cast<float>(d / s);
  }
}

TEST(HlsdPlannerTest, SoberCommandIsTheNetworksOnTheRealScan) {
  const auto model = LoadModel("hlsd-1.0");
  const HlsdPlanner planner(model, HlsdConfig{});
  PlanInput in = OpenField({4.0, 1.0});
  AddWall(&in, 1.8);
  absl::StatusOr<PlanOutput> out = planner.Plan(in);
  ASSERT_TRUE(out.ok()) << out.status();
  // The same scan straight into the network (same layout: clipped to the model's range).
  nn::Predictor predictor(*model);
  const geometry::Vec2 g = out->diagnostics.local_goal;
  EXPECT_NEAR(g.x, 4.0 / std::sqrt(17.0), 1e-9);
  EXPECT_NEAR(g.y, 1.0 / std::sqrt(17.0), 1e-9);
  const robot::Twist want = predictor.Predict(in.scan.ranges.data(), g, in.velocity);
  EXPECT_FLOAT_EQ(static_cast<float>(out->cmd.v), static_cast<float>(want.v));
  EXPECT_FLOAT_EQ(static_cast<float>(out->cmd.w), static_cast<float>(want.w));
  EXPECT_EQ(out->mode, Mode::kFollow);
  EXPECT_GT(out->diagnostics.compute_us, 0.0);
  EXPECT_EQ(planner.info().kind, "hlsd");
  EXPECT_NE(planner.info().version.find("crc"), std::string::npos);
}

TEST(HlsdPlannerTest, LocalGoalComesFromTheGlobalPath) {
  const HlsdPlanner planner(LoadModel("hlsd-1.0"), HlsdConfig{});
  PlanInput in = OpenField({5.0, 0.0});
  for (int i = 0; i <= 40; ++i) in.global_path.push_back({0.05 * i, 0.05 * i});  // 45 deg left
  absl::StatusOr<PlanOutput> out = planner.Plan(in);
  ASSERT_TRUE(out.ok());
  EXPECT_NEAR(std::atan2(out->diagnostics.local_goal.y, out->diagnostics.local_goal.x), M_PI / 4,
              1e-6);
  EXPECT_GT(out->cmd.w, 0.2) << "turns left towards the path";
}

TEST(HlsdPlannerTest, GoalReachedStopsTheRobot) {
  const HlsdPlanner planner(LoadModel("hlsd-1.0"), HlsdConfig{});
  absl::StatusOr<PlanOutput> out = planner.Plan(OpenField({0.1, 0.05}));
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->mode, Mode::kGoalReached);
  EXPECT_EQ(out->cmd.v, 0.0);
  EXPECT_EQ(out->cmd.w, 0.0);
}

TEST(HlsdPlannerTest, MaxSpeedCapsTheCommand) {
  const HlsdPlanner planner(LoadModel("hlsd-1.0"), HlsdConfig{});
  PlanInput in = OpenField({5.0, 0.0});
  const double free_v = planner.Plan(in)->cmd.v;
  ASSERT_GT(free_v, 0.3);
  in.max_speed = 0.2;
  EXPECT_LE(planner.Plan(in)->cmd.v, 0.2);
}

TEST(HlsdPlannerTest, RefusesBadInputAndForeignState) {
  const HlsdPlanner planner(LoadModel("hlsd-0.4"), HlsdConfig{});
  PlanInput in = OpenField({5.0, 0.0});
  in.scan.ranges[10] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(planner.Plan(in).status().code(), absl::StatusCode::kInvalidArgument);
  in = OpenField({5.0, 0.0});
  in.state = EncodeState(PlannerState{}, StateOwner(StateKind::kLfh, "hlsd-0.4"));
  EXPECT_EQ(planner.Plan(in).status().code(), absl::StatusCode::kInvalidArgument);
  in.state = EncodeState(PlannerState{}, StateOwner(StateKind::kHlsd, "hlsd-1.0"));
  EXPECT_EQ(planner.Plan(in).status().code(), absl::StatusCode::kInvalidArgument);
  in.state = EncodeState(PlannerState{}, StateOwner(StateKind::kHlsd, "hlsd-0.4"));
  EXPECT_TRUE(planner.Plan(in).ok());
  in.state = "garbage";
  EXPECT_EQ(planner.Plan(in).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(HlsdPlannerTest, SafetyLayerPassesSafeCommandsAndNeverReturnsAColliding) {
  HlsdConfig config;
  config.safety = true;
  const auto model = LoadModel("hlsd-1.0");
  const HlsdPlanner guarded(model, config);
  const HlsdPlanner sober(model, HlsdConfig{});
  EXPECT_EQ(guarded.info().name, "hlsd-1.0");
  EXPECT_TRUE(guarded.info().safety);
  int follows = 0, guarded_cycles = 0;
  // Walls across the way from 1 cm ahead of the checked outline (0.458 m long + 2 cm: its front
  // at 0.249 m), and walls along the left from 1 cm beside it (its side at 0.228 m) with the
  // goal ahead-left: the network trained with clearance keeps off walls ahead, and its turn
  // towards a goal beyond a wall beside it is what the guard has to stop.
  std::vector<PlanInput> scenes;
  for (double wall = 0.26; wall < 1.5; wall += 0.02) {
    for (double gy : {-2.0, 0.0, 2.0}) {
      scenes.push_back(OpenField({5.0, gy}));
      AddWall(&scenes.back(), wall);
    }
  }
  for (double side = 0.24; side < 0.6; side += 0.02) {
    for (double gy : {0.5, 2.0, 5.0}) {
      scenes.push_back(OpenField({2.0, gy}));
      AddLeftWall(&scenes.back(), side);
    }
  }
  for (PlanInput& in : scenes) {
    in.velocity = {1.0, 0.0};
    const absl::StatusOr<PlanOutput> g = guarded.Plan(in);
    const absl::StatusOr<PlanOutput> s = sober.Plan(in);
    ASSERT_TRUE(g.ok() && s.ok());
    if (g->mode == Mode::kFollow) {
      ++follows;
      EXPECT_EQ(g->cmd.v, s->cmd.v) << "a safe command passes unchanged";
      EXPECT_EQ(g->cmd.w, s->cmd.w);
    } else {
      ++guarded_cycles;
      EXPECT_TRUE(g->mode == Mode::kSlowDown || g->mode == Mode::kRecovery);
      EXPECT_FALSE(g->diagnostics.reason.empty());
    }
    // Property: the command's own rollout stays clear of the walls.
    const SafetyCheck check(config.check, in.scan);
    geometry::Pose2 pose;
    for (int k = 0; k < config.check.steps; ++k) {
      pose = robot::Integrate(pose, g->cmd, config.check.step_s);
      EXPECT_FALSE(check.Collides(pose)) << "goal " << in.goal.x << ", " << in.goal.y;
    }
  }
  EXPECT_GT(follows, 0);
  EXPECT_GT(guarded_cycles, 0);
}

TEST(HlsdPlannerTest, RecoveryContinuesThroughTheStateBytes) {
  HlsdConfig config;
  config.safety = true;
  config.max_speed = 0.8;
  const HlsdPlanner planner(LoadModel("hlsd-1.0"), config);
  PlanInput in = OpenField({5.0, 0.0});
  AddWall(&in, 0.25);  // touching the front
  // A recovery in progress (as an earlier cycle's state would carry it): it backs up.
  PlannerState st;
  st.recovery = PlannerState::Recovery::kBackUp;
  st.cycles_left = 3;
  in.state = EncodeState(st, StateOwner(StateKind::kHlsd, "hlsd-1.0"));
  const absl::StatusOr<PlanOutput> out = planner.Plan(in);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->mode, Mode::kRecovery);
  EXPECT_EQ(out->cmd.v, config.recovery.backup_speed);
  absl::StatusOr<PlannerState> next =
      DecodeState(out->state, StateOwner(StateKind::kHlsd, "hlsd-1.0"));
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->recovery, PlannerState::Recovery::kBackUp);
  EXPECT_EQ(next->cycles_left, 2);
  EXPECT_EQ(next->cycle, 1u);
}

TEST(HlsdPlannerTest, ConcurrentCallsGiveTheSameAnswers) {
  const HlsdPlanner planner(LoadModel("hlsd-1.0"), HlsdConfig{});
  std::vector<PlanInput> inputs;
  for (int k = 0; k < 8; ++k) {
    PlanInput in = OpenField({3.0, -2.0 + 0.5 * k});
    AddWall(&in, 1.0 + 0.2 * k);
    inputs.push_back(in);
  }
  std::vector<robot::Twist> want;
  for (const PlanInput& in : inputs) want.push_back(planner.Plan(in)->cmd);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 50; ++round) {
        for (size_t k = 0; k < inputs.size(); ++k) {
          const robot::Twist got = planner.Plan(inputs[k])->cmd;
          if (got.v != want[k].v || got.w != want[k].w) ++mismatches[t];
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

}  // namespace
}  // namespace mirage::planning
