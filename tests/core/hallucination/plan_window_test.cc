#include "core/hallucination/plan_window.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/test_plans.h"

namespace mirage::hallucination {
namespace {

using testing::DriveRun;
using testing::DriveSegment;

TEST(PlanWindowTest, PlanStartsAtIdentityInTheRobotFrame) {
  // Drive a bit first so record 50 has a non-trivial world pose.
  const data::RecordedRun run = DriveRun({{{0.4, 0.5}, 2.0}, {{0.4, -0.3}, 10.0}});
  const std::optional<Plan> plan = ExtractPlan(run, 50, PlanConfig{});
  ASSERT_TRUE(plan.has_value());
  EXPECT_DOUBLE_EQ(plan->poses[0].x, 0.0);
  EXPECT_DOUBLE_EQ(plan->poses[0].y, 0.0);
  EXPECT_DOUBLE_EQ(plan->poses[0].yaw, 0.0);
  // Heading along +x at the start: the second pose is ahead, barely to the side.
  EXPECT_GT(plan->poses[1].x, 0.0);
  EXPECT_LT(std::abs(plan->poses[1].y), 0.01);
  // Every kept pose equals the world pose expressed in the frame of record 50.
  const geometry::Pose2 origin = run.records[50].pose;
  const geometry::Pose2 last = origin.Compose(plan->poses.back());
  bool found = false;
  for (const data::RunRecord& r : run.records) {
    if (std::hypot(r.pose.x - last.x, r.pose.y - last.y) < 1e-9) found = true;
  }
  EXPECT_TRUE(found);
  EXPECT_DOUBLE_EQ(plan->velocity.v, 0.4);
  EXPECT_DOUBLE_EQ(plan->action.w, 0.5);
}

TEST(PlanWindowTest, EndsAtTheLengthHorizon) {
  const data::RecordedRun run = DriveRun({{{1.0, 0.0}, 20.0}});
  PlanConfig config;
  config.horizon_length_m = 2.0;
  config.horizon_s = 100.0;
  const std::optional<Plan> plan = ExtractPlan(run, 0, config);
  ASSERT_TRUE(plan.has_value());
  EXPECT_NEAR(plan->Length(), 2.0, 0.021);
  EXPECT_GE(plan->Length(), 2.0);
}

TEST(PlanWindowTest, EndsAtTheTimeHorizonWhenSlow) {
  const data::RecordedRun run = DriveRun({{{0.1, 0.0}, 20.0}});
  PlanConfig config;
  config.horizon_s = 3.0;
  const std::optional<Plan> plan = ExtractPlan(run, 0, config);
  ASSERT_TRUE(plan.has_value());
  EXPECT_NEAR(plan->Length(), 0.3, 1e-6);
}

TEST(PlanWindowTest, NoPlanWhenTheRunEndsBeforeTheHorizon) {
  const data::RecordedRun run = DriveRun({{{0.4, 0.0}, 5.0}});
  PlanConfig config;  // 2.75 m or 8 s; 5 s at 0.4 m/s is 2 m
  EXPECT_FALSE(ExtractPlan(run, 0, config).has_value());
  EXPECT_FALSE(ExtractPlan(run, run.records.size(), config).has_value());
}

TEST(PlanWindowTest, KeepsPosesAtTheConfiguredSpacing) {
  PlanConfig config;
  config.pose_spacing_m = 0.05;
  config.yaw_spacing_rad = 0.2;
  const Plan plan = testing::DrivePlan({{{0.5, 0.0}, 4.0}}, config);
  for (size_t i = 1; i + 1 < plan.poses.size(); ++i) {
    const double step = plan.arc_length[i] - plan.arc_length[i - 1];
    EXPECT_GE(step, 0.05 - 1e-9);
    EXPECT_LE(step, 0.05 + 0.01 + 1e-9);  // one record (0.02 s at 0.5 m/s) past the spacing
  }
  // Turning in place: poses are kept by yaw.
  const Plan spin = testing::DrivePlan({{{0.0, 1.0}, 2.0}}, config);
  EXPECT_GE(spin.poses.size(), 10u);
  EXPECT_DOUBLE_EQ(spin.Length(), 0.0);
}

TEST(PlanWindowTest, PositionAtInterpolatesAlongThePath) {
  const Plan plan = testing::DrivePlan({{{0.5, 0.0}, 4.0}});
  EXPECT_NEAR(plan.PositionAt(1.234).x, 1.234, 1e-9);
  EXPECT_NEAR(plan.PositionAt(-1.0).x, 0.0, 1e-12);
  EXPECT_NEAR(plan.PositionAt(100.0).x, plan.Length(), 1e-12);
}

TEST(PlanWindowTest, LocalGoalIsTheFirstPointBeyondTheDistance) {
  const Plan straight = testing::DrivePlan({{{0.5, 0.0}, 6.0}});
  const geometry::Vec2 g = LocalGoal(straight, 1.5);
  EXPECT_NEAR(g.x, 1.0, 1e-9);
  EXPECT_NEAR(g.y, 0.0, 1e-9);
  // A left arc: the goal is to the left and a unit vector.
  const Plan arc = testing::DrivePlan({{{0.5, 0.5}, 6.0}});
  const geometry::Vec2 a = LocalGoal(arc, 1.5);
  EXPECT_NEAR(a.Norm(), 1.0, 1e-9);
  EXPECT_GT(a.y, 0.3);
  // A plan shorter than the distance: towards its end.
  const Plan short_plan = testing::DrivePlan({{{0.5, 0.0}, 1.0}});
  EXPECT_NEAR(LocalGoal(short_plan, 1.5).x, 1.0, 1e-9);
  // Turning in place: along the final heading.
  const Plan spin = testing::DrivePlan({{{0.0, 1.0}, 1.0}});
  const geometry::Vec2 s = LocalGoal(spin, 1.5);
  EXPECT_NEAR(s.x, std::cos(1.0), 1e-6);
  EXPECT_NEAR(s.y, std::sin(1.0), 1e-6);
}

TEST(PlanWindowTest, ValidateRejectsNonsense) {
  PlanConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.horizon_s = 0.0;
  EXPECT_FALSE(c.Validate().ok());
  c = PlanConfig{};
  c.pose_spacing_m = NAN;
  EXPECT_FALSE(c.Validate().ok());
  c = PlanConfig{};
  c.yaw_spacing_rad = -1.0;
  EXPECT_FALSE(c.Validate().ok());
}

}  // namespace
}  // namespace mirage::hallucination
