#include "robot_bridge/control_loop.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "tests/support/sanitizers.h"

// Live heap bytes of the whole test, for the constant-memory check. Not under the sanitizers,
// whose allocators own operator new.
#if !MIRAGE_TEST_SANITIZED
namespace {
std::atomic<int64_t> g_live_heap_bytes{0};

void* CountedAllocate(size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  g_live_heap_bytes.fetch_add(static_cast<int64_t>(malloc_usable_size(p)),
                              std::memory_order_relaxed);
  return p;
}
void CountedFree(void* p) {
  if (p == nullptr) return;
  g_live_heap_bytes.fetch_sub(static_cast<int64_t>(malloc_usable_size(p)),
                              std::memory_order_relaxed);
  std::free(p);
}
}  // namespace

void* operator new(size_t n) { return CountedAllocate(n); }
void* operator new[](size_t n) { return CountedAllocate(n); }
void operator delete(void* p) noexcept { CountedFree(p); }
void operator delete[](void* p) noexcept { CountedFree(p); }
void operator delete(void* p, size_t) noexcept { CountedFree(p); }
void operator delete[](void* p, size_t) noexcept { CountedFree(p); }
#endif

namespace mirage::robot_bridge {
namespace {

// A robot standing still at the origin in open space, with a goal 5 m ahead that it never
// reaches; its clock moves only when the test says.
class StillRobot final : public RobotBackend {
 public:
  StillRobot() {
    scan_.layout = geometry::LidarSpec::Ust10lx(2.5);
    scan_.layout.beams = 64;
    scan_.layout.angle_increment = 2.0 * 2.35619449 / 63.0;
    scan_.ranges.assign(64, 2.5f);
  }
  std::string Name() const override { return "still"; }
  double Now() override { return t_; }
  absl::Status WaitUntil(double t) override {
    t_ = std::max(t_, t);
    return absl::OkStatus();
  }
  std::optional<ScanReading> LatestScan() override { return ScanReading{t_, scan_}; }
  std::optional<OdometryReading> LatestOdometry() override {
    return OdometryReading{t_, geometry::Pose2{}, robot::Twist{}};
  }
  std::optional<GoalReading> LatestGoal() override {
    if (!has_goal) return std::nullopt;
    return GoalReading{1, geometry::Vec2{5.0, 0.0}};
  }
  void SendCommand(const robot::Twist&) override {}
  void ReportGoalReached(uint64_t) override {}

  void Advance(double dt) { t_ += dt; }
  bool has_goal = true;

 private:
  double t_ = 0.0;
  planning::Scan scan_;
};

// Answers every request in process: on cycle k an error when k % 7 == 3, a NaN command when
// k % 11 == 5, otherwise a command after sleeping delays_us[k % size] (none when empty).
class ScriptedLink final : public PlannerLink {
 public:
  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest&,
                                        std::chrono::steady_clock::time_point) override {
    const int64_t k = calls_++;
    if (faults && k % 7 == 3) return absl::UnavailableError("scripted");
    if (!delays_us.empty()) {
      std::this_thread::sleep_for(
          std::chrono::microseconds(delays_us[static_cast<size_t>(k) % delays_us.size()]));
    }
    v1::PlanResponse response;
    response.mutable_cmd()->set_v(faults && k % 11 == 5 ? std::nan("") : 0.3);
    response.mutable_cmd()->set_w(0.0);
    response.set_mode(v1::MODE_FOLLOW);
    response.set_planner_state("state");
    return response;
  }
  int WaitForConnected(std::chrono::steady_clock::time_point) override { return 1; }
  std::string last_server() const override { return "scripted"; }
  PlannerLinkStats stats() const override { return {}; }

  bool faults = false;
  std::vector<int> delays_us;

 private:
  int64_t calls_ = 0;
};

ControlLoopConfig Config() {
  ControlLoopConfig c;
  EXPECT_TRUE(c.Validate().ok());
  return c;
}

double NearestRank(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  const size_t rank =
      std::clamp<size_t>(static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(n))), 1, n);
  return v[rank - 1];
}

TEST(ControlLoopTest, NoAnsweredRequestGivesZeroPercentiles) {
  StillRobot robot;
  robot.has_goal = false;
  ScriptedLink link;
  ControlLoop loop(Config(), &robot, &link);
  EXPECT_EQ(loop.RequestMsPercentile(50), 0.0);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(loop.RunCycle().state, CycleState::kWaitingForGoal);
    robot.Advance(0.05);
  }
  EXPECT_EQ(loop.stats().cycles, 10);
  EXPECT_EQ(loop.request_ms().count(), 0);
  EXPECT_EQ(loop.RequestMsPercentile(50), 0.0);
  EXPECT_EQ(loop.RequestMsPercentile(99), 0.0);
}

// The percentiles the bridge prints are those of the driving cycles' round trips (errors and
// refused commands are not answers), within the histogram's documented error.
TEST(ControlLoopTest, RequestPercentilesMatchTheAnsweredRoundTripsWithinTheDocumentedError) {
  StillRobot robot;
  ScriptedLink link;
  link.faults = true;
  link.delays_us = {0, 200, 500, 1000, 3000, 300, 100, 1500};
  ControlLoop loop(Config(), &robot, &link);
  std::vector<double> answered;
  int64_t errors = 0, refused = 0;
  for (int i = 0; i < 120; ++i) {
    const CycleReport& r = loop.RunCycle();
    if (r.state == CycleState::kDriving) {
      answered.push_back(r.request_ms);
    } else if (r.reason.rfind("server:", 0) == 0) {
      ++errors;
    } else if (r.reason.rfind("non-finite", 0) == 0) {
      ++refused;
    }
    robot.Advance(0.05);
  }
  ASSERT_GT(errors, 0);
  ASSERT_GT(refused, 0);
  EXPECT_EQ(loop.stats().request_errors, errors);
  EXPECT_EQ(loop.stats().driving, static_cast<int64_t>(answered.size()));
  const LatencyHistogram& h = loop.request_ms();
  EXPECT_EQ(h.count(), static_cast<int64_t>(answered.size()));
  EXPECT_EQ(h.min_ms(), *std::min_element(answered.begin(), answered.end()));
  EXPECT_EQ(h.max_ms(), *std::max_element(answered.begin(), answered.end()));
  for (double p : {1.0, 10.0, 25.0, 50.0, 75.0, 90.0, 99.0, 100.0}) {
    const double exact = NearestRank(answered, p);
    const double allowed = exact < LatencyHistogram::kMinMs
                               ? LatencyHistogram::kMinMs
                               : LatencyHistogram::kRelativeError * exact;
    EXPECT_NEAR(loop.RequestMsPercentile(p), exact, allowed) << "p" << p;
  }
  EXPECT_GE(loop.RequestMsPercentile(100), 3.0);  // the 3 ms sleeps
}

// Issue 14: a robot driven for days must not grow. The loop's heap after a warm-up is the same
// after 200,000 more answered cycles (the old per-request vector grew by 1.6 MB over them).
TEST(ControlLoopTest, HeapDoesNotGrowWithTheNumberOfCycles) {
  if (testing::kSanitized) GTEST_SKIP() << "the sanitizers' allocators own operator new";
#if !MIRAGE_TEST_SANITIZED
  StillRobot robot;
  ScriptedLink link;
  ControlLoopConfig config = Config();
  config.navigator.replan_period_s = 1e9;  // one global plan: the cycles stay cheap
  ControlLoop loop(config, &robot, &link);
  const auto run = [&](int cycles) {
    for (int i = 0; i < cycles; ++i) {
      ASSERT_EQ(loop.RunCycle().state, CycleState::kDriving);
      robot.Advance(0.05);
    }
  };
  run(2000);
  const int64_t warm = g_live_heap_bytes.load();
  run(200000);
  const int64_t after = g_live_heap_bytes.load();
  EXPECT_EQ(loop.request_ms().count(), 202000);
  EXPECT_LE(after - warm, 1024) << "live heap " << warm << " -> " << after << " bytes";
  EXPECT_GT(loop.RequestMsPercentile(50), 0.0);
#endif
}

}  // namespace
}  // namespace mirage::robot_bridge
