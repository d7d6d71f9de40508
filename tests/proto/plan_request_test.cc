#include "proto/convert/plan_request.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/common/rng.h"
#include "core/planning/planner_factory.h"
#include "tests/support/shipped_models.h"

namespace mirage::proto_convert {
namespace {

v1::PlanRequest Request() {
  planning::Scan scan{geometry::LidarSpec::Ust10lx(30.0), std::vector<float>(720, 3.0f)};
  v1::PlanRequest r;
  r.set_policy("hlsd-1.0");
  ToLaserScan(scan, r.mutable_scan());
  r.mutable_goal()->mutable_robot_frame()->set_x(4.0);
  r.mutable_goal()->mutable_robot_frame()->set_y(1.0);
  r.mutable_velocity()->set_v(0.5);
  return r;
}

TEST(PlanRequestTest, RobotFrameRequestMapsFieldForField) {
  v1::PlanRequest r = Request();
  r.mutable_global_path()->add_points()->set_x(1.0);
  r.set_max_speed(0.7);
  r.set_planner_state("abc");
  absl::StatusOr<planning::PlanInput> in = ToPlanInput(r);
  ASSERT_TRUE(in.ok()) << in.status();
  EXPECT_EQ(in->scan.layout.beams, 720);
  EXPECT_NEAR(in->scan.layout.angle_min, -2.35619449, 1e-6);
  EXPECT_EQ(in->scan.ranges.size(), 720u);
  EXPECT_EQ(in->goal.x, 4.0);
  EXPECT_EQ(in->goal.y, 1.0);
  EXPECT_EQ(in->velocity.v, 0.5);
  EXPECT_EQ(in->max_speed, 0.7);
  EXPECT_EQ(in->state, "abc");
  ASSERT_EQ(in->global_path.size(), 1u);
  EXPECT_TRUE(planning::ValidatePlanInput(*in).ok());
}

// Property: ToPlanRequest is ToPlanInput's inverse, field for field, for random inputs (the
// scan's angles and limits up to the float32 the wire holds them in), and a reused request
// keeps nothing of the previous one.
TEST(PlanRequestTest, ToPlanRequestRoundTripsThroughToPlanInput) {
  common::Rng rng(11);
  v1::PlanRequest request;  // reused, as the bridge does
  for (int trial = 0; trial < 200; ++trial) {
    planning::PlanInput in;
    in.scan.layout.beams = static_cast<int>(rng.UniformInt(1, 2000));
    in.scan.layout.angle_min = rng.Uniform(-3.1, 0.0);
    in.scan.layout.angle_increment = rng.Uniform(1e-4, 6.2 / in.scan.layout.beams);
    in.scan.layout.range_min = rng.Uniform(0.0, 0.2);
    in.scan.layout.range_max = rng.Uniform(1.0, 60.0);
    in.scan.layout.mount = {rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(-3, 3)};
    for (int i = 0; i < in.scan.layout.beams; ++i) {
      in.scan.ranges.push_back(static_cast<float>(rng.Uniform(0.0, 70.0)));
    }
    in.goal = {rng.Uniform(-1e3, 1e3), rng.Uniform(-1e3, 1e3)};
    in.velocity = {rng.Uniform(-0.5, 2.0), rng.Uniform(-3.0, 3.0)};
    for (int k = rng.UniformInt(0, 3) == 0 ? 0 : static_cast<int>(rng.UniformInt(1, 50)); k > 0;
         --k) {
      in.global_path.push_back({rng.Uniform(-10, 10), rng.Uniform(-10, 10)});
    }
    in.max_speed = rng.Uniform(0.0, 2.0);
    in.state = std::string(static_cast<size_t>(rng.UniformInt(0, 40)), 'x');
    ToPlanRequest("lfh-1.0", in, &request);
    EXPECT_EQ(request.policy(), "lfh-1.0");
    absl::StatusOr<planning::PlanInput> back = ToPlanInput(request);
    ASSERT_TRUE(back.ok()) << back.status();
    const geometry::LidarSpec& a = in.scan.layout;
    const geometry::LidarSpec& b = back->scan.layout;
    EXPECT_EQ(b.beams, a.beams);
    EXPECT_EQ(b.angle_min, static_cast<float>(a.angle_min));
    EXPECT_EQ(b.angle_increment, static_cast<float>(a.angle_increment));
    EXPECT_EQ(b.range_min, static_cast<float>(a.range_min));
    EXPECT_EQ(b.range_max, static_cast<float>(a.range_max));
    EXPECT_EQ(b.mount.x, a.mount.x);
    EXPECT_EQ(b.mount.y, a.mount.y);
    EXPECT_EQ(b.mount.yaw, a.mount.yaw);
    EXPECT_EQ(back->scan.ranges, in.scan.ranges);
    EXPECT_EQ(back->goal.x, in.goal.x);
    EXPECT_EQ(back->goal.y, in.goal.y);
    EXPECT_EQ(back->velocity.v, in.velocity.v);
    EXPECT_EQ(back->velocity.w, in.velocity.w);
    ASSERT_EQ(back->global_path.size(), in.global_path.size());
    for (size_t k = 0; k < in.global_path.size(); ++k) {
      EXPECT_EQ(back->global_path[k].x, in.global_path[k].x);
      EXPECT_EQ(back->global_path[k].y, in.global_path[k].y);
    }
    EXPECT_EQ(back->max_speed, in.max_speed);
    EXPECT_EQ(back->state, in.state);
  }
}

TEST(PlanRequestTest, OdomFrameGoalAndPathAreTransformedIntoTheRobotFrame) {
  v1::PlanRequest r = Request();
  v1::OdomGoal* g = r.mutable_goal()->mutable_odom_frame();
  g->mutable_goal()->set_x(1.0);
  g->mutable_goal()->set_y(5.0);
  g->mutable_robot_pose()->set_x(1.0);
  g->mutable_robot_pose()->set_y(2.0);
  g->mutable_robot_pose()->set_yaw(M_PI / 2);  // facing +y
  v1::Point2D* p = r.mutable_global_path()->add_points();
  p->set_x(0.0);
  p->set_y(2.0);  // 1 m to the robot's left
  absl::StatusOr<planning::PlanInput> in = ToPlanInput(r);
  ASSERT_TRUE(in.ok()) << in.status();
  EXPECT_NEAR(in->goal.x, 3.0, 1e-12);
  EXPECT_NEAR(in->goal.y, 0.0, 1e-12);
  EXPECT_NEAR(in->global_path[0].x, 0.0, 1e-12);
  EXPECT_NEAR(in->global_path[0].y, 1.0, 1e-12);
}

TEST(PlanRequestTest, RefusesMissingOrInconsistentFields) {
  struct Case {
    const char* what;
    void (*mutate)(v1::PlanRequest*);
  };
  const Case cases[] = {
      {"scan is required", [](v1::PlanRequest* r) { r->clear_scan(); }},
      {"ranges is empty", [](v1::PlanRequest* r) { r->mutable_scan()->clear_ranges(); }},
      {"angle_max", [](v1::PlanRequest* r) { r->mutable_scan()->mutable_ranges()->RemoveLast(); }},
      {"angle_max", [](v1::PlanRequest* r) { r->mutable_scan()->set_angle_max(3.0f); }},
      {"goal is required", [](v1::PlanRequest* r) { r->clear_goal(); }},
      {"robot_pose",
       [](v1::PlanRequest* r) {
         r->mutable_goal()->mutable_odom_frame()->mutable_robot_pose()->set_x(NAN);
       }},
      {"sensor_pose",
       [](v1::PlanRequest* r) { r->mutable_scan()->mutable_sensor_pose()->set_yaw(INFINITY); }},
      {"at most",
       [](v1::PlanRequest* r) {
         for (int i = 0; i < 10001; ++i) r->mutable_global_path()->add_points();
       }},
  };
  for (const Case& c : cases) {
    v1::PlanRequest r = Request();
    c.mutate(&r);
    const absl::Status s = ToPlanInput(r).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.what;
    EXPECT_NE(s.message().find(c.what), std::string::npos) << s.message();
  }
}

// Beams 1e-20 rad apart (valid floats, a consistent angle_max) would drive the resampler's beam
// index arithmetic far out of int's range (undefined behaviour, then a loop of 1e20 steps): the
// layout is refused, by the planner too.
TEST(PlanRequestTest, BeamsFinerThanAMicroradianApartAreRefused) {
  v1::PlanRequest r = Request();
  v1::LaserScan* scan = r.mutable_scan();
  scan->clear_ranges();
  scan->add_ranges(1.0f);
  scan->add_ranges(1.0f);
  scan->set_angle_increment(1e-20f);
  scan->set_angle_max(scan->angle_min() + 1e-20f);
  absl::StatusOr<planning::PlanInput> in = ToPlanInput(r);
  ASSERT_TRUE(in.ok()) << in.status();  // the message itself is consistent
  const absl::Status s = planning::ValidatePlanInput(*in);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("angle_increment"), std::string::npos) << s.message();
  auto planner =
      planning::MakeModelPlanner(testing::LoadShippedModel("hlsd-1.0"), planning::PlannerConfig{});
  ASSERT_TRUE(planner.ok());
  EXPECT_EQ((*planner)->Plan(*in).status().code(), absl::StatusCode::kInvalidArgument);
}

// A measured velocity no ground robot reads is refused: far outside what the networks were
// trained on (1e38 overflowed their float inputs into an INTERNAL refusal).
TEST(PlanRequestTest, VelocitiesOver20AreRefused) {
  for (auto [v, w] : {std::pair{20.5, 0.0}, {0.0, -21.0}, {1e38, 0.0}, {0.0, 1e300}}) {
    v1::PlanRequest r = Request();
    r.mutable_velocity()->set_v(v);
    r.mutable_velocity()->set_w(w);
    absl::StatusOr<planning::PlanInput> in = ToPlanInput(r);
    ASSERT_TRUE(in.ok()) << in.status();
    const absl::Status s = planning::ValidatePlanInput(*in);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << v << " " << w;
    EXPECT_NE(s.message().find("velocity"), std::string::npos) << s.message();
  }
  v1::PlanRequest r = Request();
  r.mutable_velocity()->set_v(-20.0);
  r.mutable_velocity()->set_w(20.0);
  EXPECT_TRUE(planning::ValidatePlanInput(*ToPlanInput(r)).ok());
}

// An odometry-frame goal whose offset from the robot pose is too large for a double still
// becomes a finite robot-frame goal in its own direction (every finite goal is valid).
TEST(PlanRequestTest, OdomFrameGoalsThatOverflowTheTransformKeepTheirDirection) {
  const double max = std::numeric_limits<double>::max();
  v1::PlanRequest r = Request();
  v1::OdomGoal* g = r.mutable_goal()->mutable_odom_frame();
  g->mutable_robot_pose()->set_x(-max);
  g->mutable_robot_pose()->set_y(0.0);
  g->mutable_robot_pose()->set_yaw(M_PI / 2);  // facing +y: the goal at +x is to its right
  g->mutable_goal()->set_x(max);
  g->mutable_goal()->set_y(0.0);
  r.mutable_global_path()->add_points()->set_x(max);
  absl::StatusOr<planning::PlanInput> in = ToPlanInput(r);
  ASSERT_TRUE(in.ok()) << in.status();
  ASSERT_TRUE(std::isfinite(in->goal.x) && std::isfinite(in->goal.y));
  EXPECT_GT(in->goal.Norm(), 1e299);
  EXPECT_NEAR(std::atan2(in->goal.y, in->goal.x), -M_PI / 2, 1e-9);
  ASSERT_EQ(in->global_path.size(), 1u);
  EXPECT_NEAR(std::atan2(in->global_path[0].y, in->global_path[0].x), -M_PI / 2, 1e-9);
  EXPECT_TRUE(planning::ValidatePlanInput(*in).ok());
  // A pose and goal whose offset fits are transformed exactly as before.
  g->mutable_robot_pose()->set_x(1.0);
  g->mutable_goal()->set_x(3.0);
  g->mutable_goal()->set_y(0.0);
  in = ToPlanInput(r);
  ASSERT_TRUE(in.ok());
  EXPECT_NEAR(in->goal.x, 0.0, 1e-12);
  EXPECT_NEAR(in->goal.y, -2.0, 1e-12);
}

// Through the request and response messages, a planner answers exactly what it answers
// in-process: float32 scan angles still match the model's layout.
TEST(PlanRequestTest, CommandThroughTheMessagesEqualsTheInProcessCommand) {
  auto planner =
      planning::MakeModelPlanner(testing::LoadShippedModel("hlsd-1.0"), planning::PlannerConfig{});
  ASSERT_TRUE(planner.ok());
  planning::PlanInput direct;
  direct.scan = {geometry::LidarSpec::Ust10lx(30.0), std::vector<float>(720)};
  for (int i = 0; i < 720; ++i) direct.scan.ranges[i] = 0.8f + 0.002f * static_cast<float>(i % 97);
  direct.goal = {4.0, 1.0};
  direct.velocity = {0.5, 0.1};
  v1::PlanRequest r;
  ToLaserScan(direct.scan, r.mutable_scan());
  r.mutable_goal()->mutable_robot_frame()->set_x(4.0);
  r.mutable_goal()->mutable_robot_frame()->set_y(1.0);
  r.mutable_velocity()->set_v(0.5);
  r.mutable_velocity()->set_w(0.1);
  absl::StatusOr<planning::PlanInput> in = ToPlanInput(r);
  ASSERT_TRUE(in.ok());
  absl::StatusOr<planning::PlanOutput> a = (*planner)->Plan(direct);
  absl::StatusOr<planning::PlanOutput> b = (*planner)->Plan(*in);
  ASSERT_TRUE(a.ok() && b.ok());
  v1::PlanResponse response;
  ToPlanResponse(*b, (*planner)->info().version, &response);
  EXPECT_EQ(response.cmd().v(), a->cmd.v);
  EXPECT_EQ(response.cmd().w(), a->cmd.w);
  EXPECT_EQ(response.mode(), v1::MODE_FOLLOW);
  EXPECT_EQ(response.planner_state(), a->state);
  EXPECT_EQ(response.model_version(), (*planner)->info().version);
  v1::Policy policy;
  ToPolicy((*planner)->info(), &policy);
  EXPECT_EQ(policy.name(), "hlsd-1.0");
  EXPECT_EQ(policy.technique(), v1::TECHNIQUE_MINIMAL);
  EXPECT_EQ(policy.lidar().beams(), 720);
}

}  // namespace
}  // namespace mirage::proto_convert
