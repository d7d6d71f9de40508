// The Hallucinate handler in-process: properties of its answers for random trajectories
// (nothing hallucinated cuts into the plan's swept footprint, min <= max, samples within the
// envelope), cancellation between configurations and the response budget.
#include "server/hallucinate_rpc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/rng.h"
#include "core/geometry/beam_fan.h"
#include "core/hallucination/swept_footprint.h"
#include "proto/convert/hallucinate_request.h"

namespace mirage::server {
namespace {

constexpr double kTolerance = 1e-3;  // metres: float ranges and the caster's exact boundary

const hallucination::HallucinationConfig kDefaults;

// Random smooth exploration-like motion: piecewise-constant (v, w) held 0.5 to 2 s.
v1::HallucinateRequest RandomRequest(common::Rng& rng, v1::Technique technique) {
  v1::HallucinateRequest r;
  r.set_technique(technique);
  const double dt = rng.Uniform(0.02, 0.05);
  v1::Trajectory* t = r.mutable_trajectory();
  t->set_dt(dt);
  const bool as_poses = rng.Bernoulli(0.5);
  geometry::Pose2 pose{rng.Uniform(-5.0, 5.0), rng.Uniform(-5.0, 5.0), rng.Uniform(-3.0, 3.0)};
  double time = 0.0;
  while (time < 14.0) {
    const robot::Twist twist{rng.Uniform(0.1, 1.0), rng.Uniform(-1.5, 1.5)};
    const double hold = rng.Uniform(0.5, 2.0);
    for (double s = 0.0; s < hold; s += dt, time += dt) {
      if (as_poses) {
        v1::Pose2D* p = t->add_poses();
        p->set_x(pose.x);
        p->set_y(pose.y);
        p->set_yaw(pose.yaw);
        pose = robot::Integrate(pose, twist, dt);
      } else {
        t->add_commands()->set_v(twist.v);
        t->mutable_commands(t->commands_size() - 1)->set_w(twist.w);
      }
    }
  }
  r.set_max_configurations(6);
  r.set_include_geometry(true);
  if (technique == v1::TECHNIQUE_MINIMAL) r.set_samples(static_cast<int>(rng.UniformInt(0, 6)));
  r.set_seed(rng.Next());
  return r;
}

// The end point of a range on beam 'i' (robot frame).
geometry::Vec2 EndPoint(const geometry::BeamFan& fan, int i, float range) {
  const geometry::Ray ray = fan.BeamRay(i);
  return ray.origin + ray.direction * static_cast<double>(range);
}

TEST(HallucinateRpcTest, NothingHallucinatedCutsIntoThePlan) {
  common::Rng rng(2024);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    for (v1::Technique technique : {v1::TECHNIQUE_MOST_CONSTRAINED, v1::TECHNIQUE_MINIMAL}) {
      const v1::HallucinateRequest request = RandomRequest(rng, technique);
      v1::HallucinateResponse response;
      const grpc::Status s = HandleHallucinate(request, kDefaults, {}, nullptr, &response);
      ASSERT_TRUE(s.ok()) << s.error_message();
      absl::StatusOr<proto_convert::HallucinateResult> result =
          proto_convert::FromHallucinateResponse(response);
      ASSERT_TRUE(result.ok()) << result.status();
      ASSERT_EQ(result->configurations.size(), 6u) << "trial " << trial;
      const geometry::BeamFan fan(result->lidar);
      const float range_max = static_cast<float>(result->lidar.range_max);
      const int beams = result->lidar.beams;
      for (const hallucination::ConfigurationHallucination& c : result->configurations) {
        ASSERT_GE(c.plan.poses.size(), 2u);
        const hallucination::SweptFootprint swept(result->footprint, c.plan);
        auto outside = [&](float range) {
          return range >= range_max;  // no return: nothing there
        };
        const size_t n_samples = c.samples.size() / static_cast<size_t>(beams);
        if (technique == v1::TECHNIQUE_MINIMAL) {
          ASSERT_EQ(c.scan.max_range.size(), static_cast<size_t>(beams));
          EXPECT_EQ(n_samples, static_cast<size_t>(request.samples()));
        } else {
          EXPECT_TRUE(c.scan.max_range.empty());
          EXPECT_TRUE(c.samples.empty());
        }
        for (int i = 0; i < beams; ++i) {
          const float lo = c.scan.exits.exit[static_cast<size_t>(i)];
          ASSERT_GT(lo, 0.0f);
          ASSERT_LE(lo, range_max);
          if (!outside(lo)) {
            ASSERT_FALSE(swept.Contains(EndPoint(fan, i, lo), -kTolerance))
                << "trial " << trial << " beam " << i << " min range " << lo;
          }
          if (technique != v1::TECHNIQUE_MINIMAL) continue;
          const float hi = c.scan.max_range[static_cast<size_t>(i)];
          ASSERT_LE(lo, hi) << "trial " << trial << " beam " << i;
          ASSERT_LE(hi, range_max);
          if (!outside(hi)) {
            ASSERT_FALSE(swept.Contains(EndPoint(fan, i, hi), -kTolerance))
                << "trial " << trial << " beam " << i << " max range " << hi;
          }
          for (size_t k = 0; k < n_samples; ++k) {
            const float v = c.samples[k * static_cast<size_t>(beams) + static_cast<size_t>(i)];
            ASSERT_GE(v, lo) << "trial " << trial << " beam " << i << " sample " << k;
            ASSERT_LE(v, hi) << "trial " << trial << " beam " << i << " sample " << k;
            if (!outside(v)) {
              ASSERT_FALSE(swept.Contains(EndPoint(fan, i, v), -kTolerance))
                  << "trial " << trial << " beam " << i << " sample " << k;
            }
          }
          ++checked;
        }
        // The minimal set itself stays off the plan.
        for (const geometry::Segment& wall : c.scan.minimal.walls) {
          for (double u = 0.0; u <= 1.0; u += 0.1) {
            ASSERT_FALSE(swept.Contains(wall.a + (wall.b - wall.a) * u, -kTolerance));
          }
        }
        for (const geometry::Circle& point : c.scan.minimal.points) {
          EXPECT_GE(swept.Distance(point.centre), point.radius - kTolerance);
        }
      }
    }
  }
  EXPECT_GT(checked, 12 * 6 * 700);
}

TEST(HallucinateRpcTest, ConfigurationsAreTheCoreComputation) {
  common::Rng rng(7);
  const v1::HallucinateRequest request = RandomRequest(rng, v1::TECHNIQUE_MINIMAL);
  v1::HallucinateResponse response;
  ASSERT_TRUE(HandleHallucinate(request, kDefaults, {}, nullptr, &response).ok());
  const proto_convert::HallucinateQuery q =
      *proto_convert::ToHallucinateQuery(request, kDefaults, proto_convert::HallucinateLimits{});
  v1::HallucinateResponse expected;
  proto_convert::ToHallucinateResponseHeader(q.config, &expected);
  ASSERT_TRUE(hallucination::HallucinateConfigurations(
                  q.trajectory, q.configurations, q.config, q.samples, q.seed,
                  [&](const hallucination::ConfigurationHallucination& c) {
                    proto_convert::ToHallucinatedConfiguration(c, true,
                                                               expected.add_configurations());
                    return absl::OkStatus();
                  })
                  .ok());
  EXPECT_EQ(response.SerializeAsString(), expected.SerializeAsString());
}

TEST(HallucinateRpcTest, StopsWhenTheCallerCancels) {
  common::Rng rng(3);
  const v1::HallucinateRequest request = RandomRequest(rng, v1::TECHNIQUE_MINIMAL);
  int polls = 0;
  v1::HallucinateResponse response;
  const grpc::Status s = HandleHallucinate(
      request, kDefaults, {}, [&polls] { return ++polls > 2; }, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(polls, 3) << "polled once per configuration, stopped at the first cancel";
  EXPECT_EQ(response.configurations_size(), 0);
}

TEST(HallucinateRpcTest, GeometryPastTheBudgetIsResourceExhausted) {
  common::Rng rng(11);
  v1::HallucinateRequest request = RandomRequest(rng, v1::TECHNIQUE_MINIMAL);
  request.set_samples(0);
  const proto_convert::HallucinateQuery q =
      *proto_convert::ToHallucinateQuery(request, kDefaults, proto_convert::HallucinateLimits{});
  // Room for the ranges alone, not for the plans and obstacle sets on top.
  HallucinateLimits limits;
  limits.max_response_bytes = proto_convert::EstimateHallucinateResponseBytes(q) + 64;
  v1::HallucinateResponse response;
  grpc::Status s = HandleHallucinate(request, kDefaults, limits, nullptr, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("include_geometry"), std::string::npos) << s.error_message();
  EXPECT_EQ(response.configurations_size(), 0);
  request.set_include_geometry(false);
  s = HandleHallucinate(request, kDefaults, limits, nullptr, &response);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_LE(response.ByteSizeLong(), limits.max_response_bytes);
}

TEST(HallucinateRpcTest, BadRequestsAreInvalidArgument) {
  v1::HallucinateRequest request;
  v1::HallucinateResponse response;
  grpc::Status s = HandleHallucinate(request, kDefaults, {}, nullptr, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("technique"), std::string::npos) << s.error_message();
  request.set_technique(v1::TECHNIQUE_MINIMAL);
  s = HandleHallucinate(request, kDefaults, {}, nullptr, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("trajectory"), std::string::npos) << s.error_message();
}

}  // namespace
}  // namespace mirage::server
