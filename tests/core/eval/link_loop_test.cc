// Closed-loop runs with a simulated link between the robot and its planner.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/eval/closed_loop.h"
#include "core/planning/dwa_planner.h"
#include "tests/support/barn_dir.h"

namespace mirage::eval {
namespace {

sim::BarnWorld World1() {
  absl::StatusOr<sim::BarnWorld> world =
      sim::LoadBarnWorld(mirage::testing::BarnDir() + "/worlds/world_001.txt",
                         mirage::testing::BarnDir() + "/containment_walls.txt");
  EXPECT_TRUE(world.ok()) << world.status();
  return *world;
}

const planning::DwaPlanner& Dwa() {
  static const planning::DwaPlanner dwa(planning::DwaConfig{}, geometry::LidarSpec::Ust10lx(30.0));
  return dwa;
}

sim::LinkConfig Direction(double one_way_s, double jitter, double loss) {
  sim::LinkConfig l;
  l.delay_s = one_way_s;
  l.jitter_s = jitter;
  l.loss = loss;
  return l;
}

// The default config with a link of 'mode' (built in place: GCC 12 warns of a dangling pointer,
// wrongly, when a ClosedLoopConfig is returned by value from here).
struct Over : ClosedLoopConfig {
  Over(LinkMode mode, double one_way_s, double jitter = 0.0, double loss = 0.0) {
    link.mode = mode;
    link.up = Direction(one_way_s, jitter, loss);
    link.down = Direction(one_way_s, jitter, loss);
  }
};

TEST(LinkLoopTest, SyncOverAnIdealLinkIsTheLoopItself) {
  const sim::BarnWorld world = World1();
  const RunRecord direct = RunClosedLoop(world, Dwa(), ClosedLoopConfig{}, 1);
  const RunRecord linked = RunClosedLoop(world, Dwa(), Over(LinkMode::kSync, 0.0), 1);
  ASSERT_TRUE(direct.result.success);
  EXPECT_EQ(linked.result.success, direct.result.success);
  EXPECT_EQ(linked.result.time, direct.result.time);
  ASSERT_EQ(linked.result.trajectory.size(), direct.result.trajectory.size());
  EXPECT_EQ(linked.result.trajectory.back().x, direct.result.trajectory.back().x);
  EXPECT_EQ(linked.link.requests, linked.cycles);
  EXPECT_EQ(linked.link.late, 0);
}

TEST(LinkLoopTest, SyncPastItsDeadlineNeverDrives) {
  sim::BarnWorld world = World1();
  world.time_limit = 5.0;
  const RunRecord r = RunClosedLoop(world, Dwa(), Over(LinkMode::kSync, 0.05), 1);
  EXPECT_TRUE(r.result.timeout);
  EXPECT_EQ(r.link.late, r.link.requests);  // 100 ms round trips, a 40 ms deadline
  EXPECT_EQ(r.path_length, 0.0);
  EXPECT_NEAR(r.link.rtt_p50_ms, 100.0, 1e-6);
}

TEST(LinkLoopTest, PredictiveCrossesABarnWorldOverA100msRoundTrip) {
  const RunRecord r =
      RunClosedLoop(World1(), Dwa(), Over(LinkMode::kPredictive, 0.05, 0.01, 0.01), 1);
  EXPECT_TRUE(r.result.success) << "collision " << r.result.collision << " time " << r.result.time
                                << " path " << r.path_length << " stops " << r.link.horizon_stops
                                << " slowed " << r.link.onboard_slowed << " stopped "
                                << r.link.onboard_stopped << " dropped " << r.link.dropped
                                << " cycles " << r.cycles << " stuck " << r.stuck_cycles;
  EXPECT_EQ(r.plan_errors, 0) << r.first_error;
  EXPECT_EQ(r.link.predictive_cycles, r.cycles);
  EXPECT_GT(r.link.requests, 0);
  EXPECT_NEAR(r.link.rtt_p50_ms, 100.0, 10.0);
  // Stops only while the first answer is on its way (and rarely after a loss).
  EXPECT_LT(r.link.horizon_stops, r.cycles / 10);
}

TEST(LinkLoopTest, TheSameSeedGivesTheSameRun) {
  const ClosedLoopConfig c = Over(LinkMode::kPredictive, 0.04, 0.02, 0.05);
  const RunRecord a = RunClosedLoop(World1(), Dwa(), c, 4);
  const RunRecord b = RunClosedLoop(World1(), Dwa(), c, 4);
  EXPECT_EQ(a.result.time, b.result.time);
  EXPECT_EQ(a.result.trajectory.size(), b.result.trajectory.size());
  EXPECT_EQ(a.link.lost, b.link.lost);
  EXPECT_EQ(a.link.dropped, b.link.dropped);
}

TEST(LinkLoopTest, ALinkThatLosesAlmostEverythingStopsTheRobotWithoutACollision) {
  sim::BarnWorld world = World1();
  world.time_limit = 10.0;
  const RunRecord r = RunClosedLoop(world, Dwa(), Over(LinkMode::kPredictive, 0.05, 0.0, 0.95), 1);
  EXPECT_FALSE(r.result.collision);
  EXPECT_GT(r.link.horizon_stops, r.cycles / 2);
  EXPECT_GT(r.link.lost, r.link.requests / 2);
}

TEST(LinkLoopTest, AutoIsSyncOnAFastLinkAndPredictiveOnASlowOne) {
  const RunRecord fast = RunClosedLoop(World1(), Dwa(), Over(LinkMode::kAuto, 0.005), 1);
  EXPECT_TRUE(fast.result.success);
  EXPECT_EQ(fast.link.predictive_cycles, 0);
  const RunRecord slow = RunClosedLoop(World1(), Dwa(), Over(LinkMode::kAuto, 0.05), 1);
  EXPECT_TRUE(slow.result.success);
  EXPECT_GT(slow.link.predictive_cycles, slow.cycles * 9 / 10);
}

TEST(LinkLoopTest, InvalidLinksAreRefusedNamingTheDirection) {
  LinkSimConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.up.loss = 1.0;
  EXPECT_NE(c.Validate().message().find("link up"), std::string::npos);
  c = LinkSimConfig{};
  c.down.delay_s = -1.0;
  EXPECT_NE(c.Validate().message().find("link down"), std::string::npos);
  c = LinkSimConfig{};
  c.deadline_fraction = 0.0;
  EXPECT_FALSE(c.Validate().ok());
  LinkMode m;
  EXPECT_TRUE(ParseLinkMode("predictive", &m).ok());
  EXPECT_EQ(m, LinkMode::kPredictive);
  EXPECT_FALSE(ParseLinkMode("fast", &m).ok());
}

}  // namespace
}  // namespace mirage::eval
