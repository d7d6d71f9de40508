// Issue 14's cost and direction property: every policy the server serves answers a request
// whose goal is any finite distance away - 10 m to the largest double, in 16 directions -
// within a bound of compute time and memory, and the command points the goal's way. Before
// the planning reach (core/planning/local_goal.h) an lfh goal 1e7 m away took 49 s and 7.4 GB,
// and goals past 1e153 m turned the wrong way (squares overflowed). The requests go through
// the server's own conversion (proto_convert::ToPlanInput) to the planners its registry
// builds from the shipped models, as a Plan call does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/remote/plan_ahead.h"
#include "proto/convert/lookahead.h"
#include "proto/convert/plan_request.h"
#include "server/policy_registry.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/process_stats.h"
#include "tests/support/sanitizers.h"

namespace mirage::server {
namespace {

// The bound this test holds every accepted request to: 50 ms of compute on the 2-core VM (a
// far-goal plan takes at most about 0.5 ms, the largest scan about 12 ms with lfh, the largest
// lookahead about 22 ms), 500 ms in sanitized builds (as the plan_request fuzzer's bound; the
// largest lookahead takes about 190 ms there).
constexpr double kMaxComputeMs = testing::kSanitized ? 500.0 : 50.0;
// What the whole sweep may add to the process's peak memory (one plan used 7.4 GB before);
// under ASan its quarantine keeps freed memory (up to 256 MiB) resident.
constexpr double kMaxPeakGrowthMb = testing::kSanitized ? 512.0 : 64.0;
constexpr double kDeg = M_PI / 180.0;

double PeakRssMb() { return static_cast<double>(testing::ProcStatus(getpid(), "VmHWM")) / 1024.0; }

// The request: 720 +inf ranges (nothing in sight), velocity (0.3, 0), no global path.
v1::PlanRequest FarGoalRequest(const std::string& policy, double distance, double bearing) {
  v1::PlanRequest r = testing::OpenPlanRequest(policy);
  for (int i = 0; i < r.scan().ranges_size(); ++i) {
    r.mutable_scan()->set_ranges(i, std::numeric_limits<float>::infinity());
  }
  r.mutable_velocity()->set_v(0.3);
  r.mutable_goal()->mutable_robot_frame()->set_x(std::cos(bearing) * distance);
  r.mutable_goal()->mutable_robot_frame()->set_y(std::sin(bearing) * distance);
  return r;
}

class FarGoalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::shared_ptr<const PolicyRegistry>> registry =
        PolicyRegistry::Load(std::string(MIRAGE_SOURCE_DIR) + "/models", planning::PlannerConfig{});
    ASSERT_TRUE(registry.ok()) << registry.status();
    registry_ = *std::move(registry);
    ASSERT_EQ(registry_->Names().size(), 7u);  // 2 lfh, 2 hlsd sober and with safety, dwa
  }

  // Plans 'request' with 'policy'; checks the status, the time and the command's direction.
  void Check(const std::string& policy, const v1::PlanRequest& request, double bearing,
             const std::string& what) {
    const planning::Planner* planner = registry_->Find(policy);
    ASSERT_NE(planner, nullptr);
    absl::StatusOr<planning::PlanInput> input = proto_convert::ToPlanInput(request);
    ASSERT_TRUE(input.ok()) << what << ": " << input.status();
    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<planning::PlanOutput> out = planner->Plan(*input);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(out.ok()) << what << ": " << out.status();
    worst_ms_ = std::max(worst_ms_, ms);
    EXPECT_LT(ms, kMaxComputeMs) << what;
    EXPECT_NE(out->mode, planning::Mode::kGoalReached) << what;
    EXPECT_TRUE(std::isfinite(out->cmd.v) && std::isfinite(out->cmd.w)) << what;
    // The local goal the policy steered for points at the goal: exactly for HLSD and DWA
    // (the goal's own direction); for LfH along the path it plans on its 8-connected grid to
    // the window's edge, which leaves the window in a grid direction within 22.5 degrees of
    // the goal's (as it does for a goal 10 m away).
    const geometry::Vec2 lg = out->diagnostics.local_goal;
    const double tolerance = (planner->info().kind == "lfh" ? 22.5 : 0.01) * kDeg + 1e-9;
    EXPECT_NEAR(lg.Norm(), 1.0, 1e-6) << what;
    EXPECT_LE(std::abs(geometry::NormalizeAngle(std::atan2(lg.y, lg.x) - bearing)), tolerance)
        << what << ": local goal (" << lg.x << ", " << lg.y << ")";
    // The command turns towards it (clear of straight ahead and straight behind).
    if (std::abs(bearing) > 20.0 * kDeg && std::abs(bearing) < 160.0 * kDeg) {
      EXPECT_GT(out->cmd.w * bearing, 0.0)
          << what << ": w " << out->cmd.w << ", mode " << planning::ModeName(out->mode) << " ("
          << out->diagnostics.reason << ")";
    }
  }

  std::shared_ptr<const PolicyRegistry> registry_;
  double worst_ms_ = 0.0;
};

const std::vector<double>& Distances() {
  static const std::vector<double> d = {
      10.0, 1e3,   1e4,   1e5,   1e6,   1e7,   1e8,
      1e12, 1e100, 1e153, 1e154, 1e200, 1e300, std::numeric_limits<double>::max()};
  return d;
}

TEST_F(FarGoalTest, EveryPolicyAnswersEveryFiniteGoalInTimeAndTheRightWay) {
  const double peak_before = PeakRssMb();
  for (const std::string& policy : registry_->Names()) {
    for (int k = 0; k < 16; ++k) {
      const double bearing = geometry::NormalizeAngle(k * (M_PI / 8.0) + 0.1);
      for (double distance : Distances()) {
        Check(policy, FarGoalRequest(policy, distance, bearing), bearing,
              absl::StrFormat("%s goal %g m at %.1f deg", policy, distance, bearing / kDeg));
      }
    }
  }
  const double growth = PeakRssMb() - peak_before;
  EXPECT_LT(growth, kMaxPeakGrowthMb);
  std::printf("worst plan %.2f ms, peak memory +%.1f MB over %zu policies\n", worst_ms_, growth,
              registry_->Names().size());
}

// The same with a global path whose end is far away: the path ahead ends at the planning
// reach, so it costs what a short one does and steers the same way.
TEST_F(FarGoalTest, FarPathPointsAreBoundedToo) {
  for (const std::string& policy : registry_->Names()) {
    for (int k = 0; k < 8; ++k) {
      const double bearing = geometry::NormalizeAngle(k * (M_PI / 4.0) + 0.1);
      for (double distance : {1e6, 1e12, 1e300, std::numeric_limits<double>::max()}) {
        v1::PlanRequest r = FarGoalRequest(policy, distance, bearing);
        v1::Path* path = r.mutable_global_path();
        for (double s : {0.0, 0.5, 1.0}) {
          v1::Point2D* p = path->add_points();
          p->set_x(std::cos(bearing) * s);
          p->set_y(std::sin(bearing) * s);
        }
        *path->add_points() = r.goal().robot_frame();
        Check(policy, r, bearing,
              absl::StrFormat("%s path to %g m at %.1f deg", policy, distance, bearing / kDeg));
      }
    }
  }
}

// The other size that sets a request's cost: the largest scan a request may carry (100000
// beams, returns all round 2 m away), with a far goal, to every policy.
TEST_F(FarGoalTest, TheLargestScanIsBoundedToo) {
  for (const std::string& policy : registry_->Names()) {
    v1::PlanRequest r = FarGoalRequest(policy, 1e9, 0.7);
    constexpr int kBeams = 100000;
    v1::LaserScan* scan = r.mutable_scan();
    const float inc = static_cast<float>(2.0 * M_PI / kBeams);
    scan->set_angle_min(static_cast<float>(-M_PI));
    scan->set_angle_increment(inc);
    scan->set_angle_max(scan->angle_min() + (kBeams - 1) * inc);
    scan->clear_ranges();
    for (int i = 0; i < kBeams; ++i) scan->add_ranges(2.0f);
    const planning::Planner* planner = registry_->Find(policy);
    absl::StatusOr<planning::PlanInput> input = proto_convert::ToPlanInput(r);
    ASSERT_TRUE(input.ok()) << input.status();
    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<planning::PlanOutput> out = planner->Plan(*input);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(out.ok()) << policy << ": " << out.status();
    EXPECT_LT(ms, kMaxComputeMs) << policy;
    std::printf("%-16s 100000 beams: %.2f ms\n", policy.c_str(), ms);
  }
}

// A request of the largest sizes a lookahead may carry: 100000 beams all round with returns
// 'range' m away, a global path of 10000 points (0.4 mm apart) towards the goal when
// 'with_path', 64 commands in flight over 2 s (straight on at 0.5 m/s) and 20 horizon steps.
v1::PlanRequest LargestLookaheadRequest(const std::string& policy, double bearing, float range,
                                        bool with_path) {
  v1::PlanRequest r = FarGoalRequest(policy, 1e9, bearing);
  constexpr int kBeams = 100000;
  v1::LaserScan* scan = r.mutable_scan();
  const float inc = static_cast<float>(2.0 * M_PI / kBeams);
  scan->set_angle_min(static_cast<float>(-M_PI));
  scan->set_angle_increment(inc);
  scan->set_angle_max(scan->angle_min() + (kBeams - 1) * inc);
  scan->set_range_max(30.0f);
  scan->clear_ranges();
  for (int i = 0; i < kBeams; ++i) scan->add_ranges(range);
  for (int i = 0; with_path && i < 10000; ++i) {
    v1::Point2D* p = r.mutable_global_path()->add_points();
    p->set_x(std::cos(bearing) * 4.0 * i / 10000.0);
    p->set_y(std::sin(bearing) * 4.0 * i / 10000.0);
  }
  remote::Lookahead ahead;
  ahead.in_flight.assign(
      remote::kMaxInFlight,
      remote::TimedCommand{{0.5, 0.0}, remote::kMaxInFlightS / remote::kMaxInFlight});
  ahead.steps = remote::kMaxHorizonSteps;
  ahead.period_s = 0.1;
  proto_convert::ToLookaheadProto(ahead, r.mutable_lookahead());
  return r;
}

// Issue 14's cost property for lookahead requests: a horizon is 20 plans and a scan moved per
// step, so at the largest sizes it took 99-123 ms (hlsd), 112-142 ms (lfh) and 135-232 ms (dwa,
// the most with the path) here before each step's scan was binned to 4096 beams and its path
// thinned to 1000 points; now at most about 22 ms. Every policy answers within the
// per-request bound, and the horizon still turns towards the goal (40 degrees left, along the
// path when there is one) where the returns leave it room.
TEST_F(FarGoalTest, LookaheadAtTheLargestSizesIsBoundedToo) {
  const double bearing = 0.7;
  for (const std::string& policy : registry_->Names()) {
    for (const bool with_path : {false, true}) {
      for (const float range : {3.0f, 5.0f, 10.0f}) {
        const v1::PlanRequest r = LargestLookaheadRequest(policy, bearing, range, with_path);
        const std::string what = absl::StrFormat("%s, returns %.0f m, %s", policy, range,
                                                 with_path ? "10000-point path" : "no path");
        const planning::Planner* planner = registry_->Find(policy);
        absl::StatusOr<planning::PlanInput> input = proto_convert::ToPlanInput(r);
        ASSERT_TRUE(input.ok()) << what << ": " << input.status();
        const auto start = std::chrono::steady_clock::now();
        absl::StatusOr<remote::PlanAheadOutput> out =
            remote::PlanAhead(*planner, *input, proto_convert::ToLookahead(r.lookahead()));
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        ASSERT_TRUE(out.ok()) << what << ": " << out.status();
        EXPECT_LT(ms, kMaxComputeMs) << what;
        ASSERT_EQ(out->horizon.size(), static_cast<size_t>(remote::kMaxHorizonSteps)) << what;
        for (const robot::Twist& t : out->horizon) {
          EXPECT_TRUE(std::isfinite(t.v) && std::isfinite(t.w)) << what;
        }
        // 2 s straight on at up to 0.5 m/s: the answer applies about 1 m ahead, still facing
        // +x, with the goal (and the path) to the left.
        EXPECT_GT(out->predicted.pose.x, 0.5) << what;
        EXPECT_NEAR(out->predicted.pose.yaw, 0.0, 1e-9) << what;
        if (range > 5.0f) {
          EXPECT_GT(out->horizon[0].w, 0.0)
              << what << ": mode " << planning::ModeName(out->first.mode) << " ("
              << out->first.diagnostics.reason << ")";
        }
        std::printf("%-16s lookahead 20 steps, %s: %.2f ms\n", policy.c_str(), what.c_str(), ms);
      }
    }
  }
}

}  // namespace
}  // namespace mirage::server
