#include "proto/convert/hallucinate_request.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace mirage::proto_convert {
namespace {

constexpr size_t kBudget = size_t{4} << 20;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// 12 s of a gentle left arc as 300 commands at 25 Hz: long enough for many plans.
v1::HallucinateRequest ArcRequest(v1::Technique technique) {
  v1::HallucinateRequest r;
  r.set_technique(technique);
  r.mutable_trajectory()->set_dt(0.04);
  for (int i = 0; i < 300; ++i) {
    v1::Twist2D* c = r.mutable_trajectory()->add_commands();
    c->set_v(0.5);
    c->set_w(0.3);
  }
  return r;
}

// The same motion as poses.
v1::HallucinateRequest PoseRequest() {
  v1::HallucinateRequest r;
  r.set_technique(v1::TECHNIQUE_MINIMAL);
  r.mutable_trajectory()->set_dt(0.04);
  for (int i = 0; i < 300; ++i) {
    v1::Pose2D* p = r.mutable_trajectory()->add_poses();
    p->set_x(0.02 * i);
    p->set_y(0.001 * i);
    p->set_yaw(0.0);
  }
  return r;
}

absl::StatusOr<HallucinateQuery> Convert(const v1::HallucinateRequest& r, size_t budget = kBudget) {
  HallucinateLimits limits;
  limits.max_response_bytes = budget;
  return ToHallucinateQuery(r, hallucination::HallucinationConfig{}, limits);
}

struct BadCase {
  std::string name;
  std::function<void(v1::HallucinateRequest*)> edit;
  absl::StatusCode code;
  std::string mentions;  // a substring of the message (the field)
};

TEST(HallucinateRequestTest, GoodRequestsConvert) {
  absl::StatusOr<HallucinateQuery> q = Convert(ArcRequest(v1::TECHNIQUE_MOST_CONSTRAINED));
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_EQ(q->trajectory.records.size(), 301u);
  EXPECT_EQ(q->config.technique, data::Technique::kMostConstrained);
  EXPECT_EQ(q->config.lidar.beams, 720);
  EXPECT_DOUBLE_EQ(q->config.lidar.range_max, 2.5);
  EXPECT_FALSE(q->config.flip);
  EXPECT_FALSE(q->configurations.empty());
  EXPECT_LE(q->configurations.size(), 512u);

  v1::HallucinateRequest r = PoseRequest();
  r.set_samples(5);
  r.set_seed(9);
  r.set_max_configurations(3);
  r.set_include_geometry(true);
  v1::LidarLayout* l = r.mutable_lidar();
  l->set_beams(90);
  l->set_angle_min(-1.5);
  l->set_angle_increment(3.0 / 89);
  l->set_range_min(0.05);
  l->set_range_max(4.0);
  l->mutable_sensor_pose()->set_x(0.1);
  q = Convert(r);
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_EQ(q->config.technique, data::Technique::kMinimal);
  EXPECT_EQ(q->configurations.size(), 3u);
  EXPECT_EQ(q->samples, 5);
  EXPECT_EQ(q->seed, 9u);
  EXPECT_TRUE(q->include_geometry);
  EXPECT_EQ(q->config.lidar.beams, 90);
  EXPECT_DOUBLE_EQ(q->config.lidar.mount.x, 0.1);
  // Velocities estimated from the poses: 0.02 m per 0.04 s, about 0.5 m/s.
  EXPECT_NEAR(q->trajectory.records[10].velocity.v, 0.5, 0.01);
}

TEST(HallucinateRequestTest, EveryBadInputNamesItsField) {
  const auto kInvalid = absl::StatusCode::kInvalidArgument;
  const std::vector<BadCase> cases = {
      {"no technique", [](auto* r) { r->set_technique(v1::TECHNIQUE_UNSPECIFIED); }, kInvalid,
       "technique"},
      {"unknown technique", [](auto* r) { r->set_technique(static_cast<v1::Technique>(7)); },
       kInvalid, "technique 7"},
      {"no trajectory", [](auto* r) { r->clear_trajectory(); }, kInvalid, "trajectory"},
      {"empty trajectory", [](auto* r) { r->mutable_trajectory()->clear_commands(); }, kInvalid,
       "poses or commands"},
      {"both", [](auto* r) { r->mutable_trajectory()->add_poses(); }, kInvalid, "both poses"},
      {"dt zero", [](auto* r) { r->mutable_trajectory()->set_dt(0.0); }, kInvalid, "trajectory.dt"},
      {"dt negative", [](auto* r) { r->mutable_trajectory()->set_dt(-0.1); }, kInvalid,
       "trajectory.dt"},
      {"dt NaN", [](auto* r) { r->mutable_trajectory()->set_dt(kNaN); }, kInvalid, "trajectory.dt"},
      {"dt absurd", [](auto* r) { r->mutable_trajectory()->set_dt(3600.0); }, kInvalid,
       "trajectory.dt"},
      {"command NaN", [](auto* r) { r->mutable_trajectory()->mutable_commands(17)->set_w(kNaN); },
       kInvalid, "trajectory.commands[17]"},
      {"command absurd", [](auto* r) { r->mutable_trajectory()->mutable_commands(3)->set_v(1e9); },
       kInvalid, "trajectory.commands[3]"},
      {"velocities with commands", [](auto* r) { r->mutable_trajectory()->add_velocities(); },
       kInvalid, "trajectory.velocities"},
      {"too many commands",
       [](auto* r) {
         for (int i = 0; i < kMaxTrajectoryPoses; ++i) r->mutable_trajectory()->add_commands();
       },
       kInvalid, "at most 10000"},
      {"too short",
       [](auto* r) {
         while (r->trajectory().commands_size() > 10) {
           r->mutable_trajectory()->mutable_commands()->RemoveLast();
         }
       },
       kInvalid, "horizon"},
      {"samples negative", [](auto* r) { r->set_samples(-1); }, kInvalid, "samples"},
      {"samples too many",
       [](auto* r) {
         r->set_technique(v1::TECHNIQUE_MINIMAL);
         r->set_samples(65);
       },
       kInvalid, "samples"},
      {"samples with most constrained", [](auto* r) { r->set_samples(2); }, kInvalid,
       "TECHNIQUE_MINIMAL only"},
      {"max_configurations negative", [](auto* r) { r->set_max_configurations(-3); }, kInvalid,
       "max_configurations"},
      {"max_configurations too many", [](auto* r) { r->set_max_configurations(513); }, kInvalid,
       "max_configurations"},
      {"no beams", [](auto* r) { r->mutable_lidar()->set_beams(0); }, kInvalid, "lidar.beams"},
      {"too many beams",
       [](auto* r) {
         r->mutable_lidar()->set_beams(4097);
         r->mutable_lidar()->set_angle_increment(0.001);
         r->mutable_lidar()->set_range_max(2.0);
       },
       kInvalid, "lidar.beams"},
      {"zero increment",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_range_max(2.0);
       },
       kInvalid, "lidar.angle_increment"},
      {"increment over 2 pi",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_angle_increment(1.0);
         r->mutable_lidar()->set_range_max(2.0);
       },
       kInvalid, "lidar.angle_increment"},
      {"angle_min NaN",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_angle_min(kNaN);
         r->mutable_lidar()->set_angle_increment(0.1);
         r->mutable_lidar()->set_range_max(2.0);
       },
       kInvalid, "lidar.angle_min"},
      {"range_min negative",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_angle_increment(0.1);
         r->mutable_lidar()->set_range_min(-1.0);
         r->mutable_lidar()->set_range_max(2.0);
       },
       kInvalid, "lidar.range_min"},
      {"range_max below range_min",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_angle_increment(0.1);
         r->mutable_lidar()->set_range_min(3.0);
         r->mutable_lidar()->set_range_max(2.0);
       },
       kInvalid, "lidar.range_max"},
      {"range_max absurd",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_angle_increment(0.1);
         r->mutable_lidar()->set_range_max(1e6);
       },
       kInvalid, "lidar.range_max"},
      {"sensor outside the robot",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_angle_increment(0.1);
         r->mutable_lidar()->set_range_max(2.0);
         r->mutable_lidar()->mutable_sensor_pose()->set_x(2.0);
       },
       kInvalid, "lidar.sensor_pose"},
      {"sensor NaN",
       [](auto* r) {
         r->mutable_lidar()->set_beams(10);
         r->mutable_lidar()->set_angle_increment(0.1);
         r->mutable_lidar()->set_range_max(2.0);
         r->mutable_lidar()->mutable_sensor_pose()->set_yaw(kNaN);
       },
       kInvalid, "lidar.sensor_pose"},
  };
  for (const BadCase& c : cases) {
    v1::HallucinateRequest r = ArcRequest(v1::TECHNIQUE_MOST_CONSTRAINED);
    c.edit(&r);
    absl::StatusOr<HallucinateQuery> q = Convert(r);
    ASSERT_FALSE(q.ok()) << c.name;
    EXPECT_EQ(q.status().code(), c.code) << c.name << ": " << q.status();
    EXPECT_NE(q.status().message().find(c.mentions), std::string::npos)
        << c.name << ": " << q.status();
  }
}

TEST(HallucinateRequestTest, BadPosesNameTheirIndex) {
  const auto kInvalid = absl::StatusCode::kInvalidArgument;
  const std::vector<BadCase> cases = {
      {"pose NaN", [](auto* r) { r->mutable_trajectory()->mutable_poses(5)->set_yaw(kNaN); },
       kInvalid, "trajectory.poses[5]"},
      {"pose inf",
       [](auto* r) {
         r->mutable_trajectory()->mutable_poses(0)->set_x(std::numeric_limits<double>::infinity());
       },
       kInvalid, "trajectory.poses[0]"},
      {"pose far away", [](auto* r) { r->mutable_trajectory()->mutable_poses(9)->set_y(-1e7); },
       kInvalid, "trajectory.poses[9]"},
      {"one pose",
       [](auto* r) {
         r->mutable_trajectory()->clear_poses();
         r->mutable_trajectory()->add_poses();
       },
       kInvalid, "trajectory"},
      {"velocity count", [](auto* r) { r->mutable_trajectory()->add_velocities(); }, kInvalid,
       "trajectory.velocities"},
      {"velocity NaN",
       [](auto* r) {
         for (int i = 0; i < r->trajectory().poses_size(); ++i) {
           r->mutable_trajectory()->add_velocities()->set_v(0.4);
         }
         r->mutable_trajectory()->mutable_velocities(42)->set_w(kNaN);
       },
       kInvalid, "trajectory.velocities[42]"},
      {"too many poses",
       [](auto* r) {
         for (int i = 0; i < kMaxTrajectoryPoses; ++i) r->mutable_trajectory()->add_poses();
       },
       kInvalid, "trajectory.poses"},
      // 0.9 rad in 0.04 s: 22.5 rad/s (alternating headings made every pose a plan point).
      {"heading turns too fast",
       [](auto* r) { r->mutable_trajectory()->mutable_poses(77)->set_yaw(0.9); }, kInvalid,
       "trajectory.poses[77] turns"},
  };
  for (const BadCase& c : cases) {
    v1::HallucinateRequest r = PoseRequest();
    c.edit(&r);
    absl::StatusOr<HallucinateQuery> q = Convert(r);
    ASSERT_FALSE(q.ok()) << c.name;
    EXPECT_EQ(q.status().code(), c.code) << c.name << ": " << q.status();
    EXPECT_NE(q.status().message().find(c.mentions), std::string::npos)
        << c.name << ": " << q.status();
  }
}

TEST(HallucinateRequestTest, AnAnswerOverTheBudgetIsRefusedUpFront) {
  v1::HallucinateRequest r = ArcRequest(v1::TECHNIQUE_MINIMAL);
  r.set_samples(64);
  r.set_max_configurations(512);
  absl::StatusOr<HallucinateQuery> q = Convert(r);
  ASSERT_EQ(q.status().code(), absl::StatusCode::kResourceExhausted) << q.status();
  EXPECT_NE(q.status().message().find("fewer configurations"), std::string::npos) << q.status();
  EXPECT_NE(q.status().message().find("samples"), std::string::npos) << q.status();
  // Fewer samples fit.
  r.set_samples(1);
  r.set_max_configurations(20);
  q = Convert(r);
  ASSERT_TRUE(q.ok()) << q.status();
  // A tiny budget refuses even one configuration.
  r.set_max_configurations(1);
  EXPECT_EQ(Convert(r, 1000).status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(HallucinateRequestTest, TheServersLimitsApply) {
  HallucinateLimits limits;
  limits.max_samples = 2;
  limits.max_configurations = 1000;
  v1::HallucinateRequest r = ArcRequest(v1::TECHNIQUE_MINIMAL);
  r.set_samples(3);
  absl::StatusOr<HallucinateQuery> q = ToHallucinateQuery(r, {}, limits);
  ASSERT_EQ(q.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(q.status().message().find("samples must be in [0, 2]"), std::string::npos)
      << q.status();
  r.set_samples(0);
  r.set_max_configurations(700);  // over the default 512, within this server's 1000
  for (int i = 0; i < 600; ++i) r.mutable_trajectory()->add_commands()->set_v(0.3);
  q = ToHallucinateQuery(r, {}, limits);
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_EQ(q->configurations.size(), 700u);
  r.set_max_configurations(0);  // 0: the server's own maximum
  q = ToHallucinateQuery(r, {}, limits);
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_GT(q->configurations.size(), 700u);
  EXPECT_LE(q->configurations.size(), 1000u);
}

// The estimate bounds the real encoded size of the answer without geometry.
TEST(HallucinateRequestTest, EstimateBoundsTheEncodedResponse) {
  for (v1::Technique t : {v1::TECHNIQUE_MOST_CONSTRAINED, v1::TECHNIQUE_MINIMAL}) {
    v1::HallucinateRequest r = ArcRequest(t);
    r.set_max_configurations(6);
    if (t == v1::TECHNIQUE_MINIMAL) r.set_samples(3);
    const HallucinateQuery q = *Convert(r);
    v1::HallucinateResponse response;
    ToHallucinateResponseHeader(q.config, &response);
    ASSERT_TRUE(hallucination::HallucinateConfigurations(
                    q.trajectory, q.configurations, q.config, q.samples, q.seed,
                    [&](const hallucination::ConfigurationHallucination& c) {
                      ToHallucinatedConfiguration(c, false, response.add_configurations());
                      return absl::OkStatus();
                    })
                    .ok());
    EXPECT_EQ(response.configurations_size(), 6);
    EXPECT_LE(response.ByteSizeLong(), EstimateHallucinateResponseBytes(q));
    EXPECT_GE(response.ByteSizeLong(), EstimateHallucinateResponseBytes(q) * 9 / 10);
  }
}

TEST(HallucinateRequestTest, ResponseRoundTripsToCore) {
  v1::HallucinateRequest r = ArcRequest(v1::TECHNIQUE_MINIMAL);
  r.set_max_configurations(2);
  r.set_samples(2);
  const HallucinateQuery q = *Convert(r);
  std::vector<hallucination::ConfigurationHallucination> core;
  v1::HallucinateResponse response;
  ToHallucinateResponseHeader(q.config, &response);
  ASSERT_TRUE(hallucination::HallucinateConfigurations(
                  q.trajectory, q.configurations, q.config, q.samples, q.seed,
                  [&](const hallucination::ConfigurationHallucination& c) {
                    core.push_back(c);
                    ToHallucinatedConfiguration(c, true, response.add_configurations());
                    return absl::OkStatus();
                  })
                  .ok());
  absl::StatusOr<HallucinateResult> back = FromHallucinateResponse(response);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->lidar.beams, q.config.lidar.beams);
  EXPECT_DOUBLE_EQ(back->footprint.HalfWidth(), q.config.footprint.HalfWidth());
  ASSERT_EQ(back->configurations.size(), core.size());
  for (size_t k = 0; k < core.size(); ++k) {
    const auto &a = core[k], &b = back->configurations[k];
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.scan.exits.exit, b.scan.exits.exit);
    EXPECT_EQ(a.scan.max_range, b.scan.max_range);
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_EQ(a.plan.poses.size(), b.plan.poses.size());
    EXPECT_NEAR(a.plan.Length(), b.plan.Length(), 1e-9);
    EXPECT_EQ(a.scan.minimal.walls.size(), b.scan.minimal.walls.size());
    EXPECT_EQ(a.scan.minimal.points.size(), b.scan.minimal.points.size());
  }
  response.mutable_configurations(1)->mutable_ranges()->RemoveLast();
  EXPECT_EQ(FromHallucinateResponse(response).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mirage::proto_convert
