// End-to-end: the bridge's control loop driving the simulated robot through a real
// mirage-server across a simulated network in simulation time (robot_bridge/simulated_network.h)
// gives what `mirage eval` gives over the same link: the same round trips, losses and late
// answers, and the same run - for the old link (a late or lost answer is a stop at the deadline;
// an answer in time takes over within the period) and the new one (pipelined requests, horizons,
// the onboard check).
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/eval/closed_loop.h"
#include "core/planning/planner_factory.h"
#include "core/sim/barn_world.h"
#include "robot_bridge/control_loop.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/sim_robot.h"
#include "robot_bridge/simulated_network.h"
#include "tests/support/barn_dir.h"
#include "tests/support/server_process.h"
#include "tests/support/shipped_models.h"

namespace mirage {
namespace {

using robot_bridge::NetworkStats;

sim::BarnWorld World(int index) { return testing::LoadTestWorld(index); }

struct Case {
  const char* name;
  robot_bridge::LinkMode bridge_mode;
  eval::LinkMode eval_mode;
  sim::LinkConfig one_way;
  // Bit for bit; otherwise to a few percent. The new link's horizon steps after the first come
  // out of the server and out of the in-process planner a few float ulps apart (seen from the
  // 56th request on in world 1), so its runs drift apart by a cycle or two; its onboard check
  // also brakes with the bridge's limits, which the sync comparison lifts.
  bool exact;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

sim::LinkConfig OneWay(double delay_s, double jitter_s, double loss, bool in_order) {
  sim::LinkConfig c;
  c.delay_s = delay_s;
  c.jitter_s = jitter_s;
  c.loss = loss;
  c.in_order = in_order;
  return c;
}

class SimulatedNetworkEndToEndTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    std::string line;
    ASSERT_TRUE(server_.Start(
        MIRAGE_SERVER_BINARY,
        {"--models", std::string(MIRAGE_SOURCE_DIR) + "/models", "--log-level", "warn"}, &line))
        << line;
  }
  testing::ServerProcess server_;
};

TEST_P(SimulatedNetworkEndToEndTest, TheBridgeDrivesAsTheEvaluationOverTheSameLink) {
  const Case& c = GetParam();
  const auto model = testing::LoadShippedModel("hlsd-1.0");
  absl::StatusOr<std::unique_ptr<planning::Planner>> planner =
      planning::MakeModelPlanner(model, planning::PlannerConfig{});
  ASSERT_TRUE(planner.ok()) << planner.status();
  for (int world : {1, 50}) {
    SCOPED_TRACE(absl::StrCat("world ", world));
    eval::ClosedLoopConfig eval_config;
    eval_config.link.mode = c.eval_mode;
    eval_config.link.up = c.one_way;
    eval_config.link.down = c.one_way;
    const eval::RunRecord expected = eval::RunClosedLoop(World(world), **planner, eval_config, 1);

    robot_bridge::SimRobotOptions robot_options;  // seed 1, as the evaluation's run
    absl::StatusOr<std::unique_ptr<robot_bridge::SimRobot>> robot =
        robot_bridge::SimRobot::Create(World(world), robot_options);
    ASSERT_TRUE(robot.ok()) << robot.status();
    robot_bridge::PlannerLinkOptions link_options;
    link_options.servers = {server_.target()};
    absl::StatusOr<std::unique_ptr<robot_bridge::PlannerLink>> link =
        robot_bridge::PlannerLink::Create(link_options);
    ASSERT_TRUE(link.ok()) << link.status();
    // The robot waits up to 10 s of wall time for each answer: no load can change the run.
    robot_bridge::SimulatedNetwork network(c.one_way, c.one_way, 1, link->get(), 10.0);
    robot_bridge::ControlLoopConfig config;
    config.policy = "hlsd-1.0";
    config.link_mode = c.bridge_mode;
    if (c.exact) {
      // As in bridge_end_to_end_test: the bridge leaves the acceleration limits to the robot,
      // whose clamp rounds differently in the last bit from the bridge's (the same in exact
      // arithmetic), which a closed loop would amplify.
      config.limits.linear_accel = 1e9;
      config.limits.angular_accel = 1e9;
    }
    robot_bridge::ControlLoop loop(config, robot->get(), link->get(), nullptr, &network);
    std::atomic<bool> stop{false};
    ASSERT_TRUE(loop.Run(stop).ok());

    const sim::EpisodeResult& r = (*robot)->result();
    const NetworkStats& n = network.stats();
    EXPECT_TRUE(r.success) << "first stop: " << loop.stats().first_stop_reason;
    EXPECT_EQ(r.success, expected.result.success);
    EXPECT_EQ(r.collision, expected.result.collision);
    if (c.exact) {
      EXPECT_EQ(n.requests, expected.link.requests);
      EXPECT_EQ(n.lost, expected.link.lost);
      EXPECT_EQ(n.late, expected.link.late);
      EXPECT_GT(n.lost + n.late, 0) << "the link should bite";
      EXPECT_EQ(loop.stats().stopped, n.lost + n.late) << "each miss a stop, nothing else";
      EXPECT_NEAR(r.time, expected.result.time, 1e-9);
      ASSERT_EQ(r.trajectory.size(), expected.result.trajectory.size());
      EXPECT_EQ(r.trajectory.back().x, expected.result.trajectory.back().x);
      EXPECT_EQ(r.trajectory.back().y, expected.result.trajectory.back().y);
    } else {
      EXPECT_NEAR(static_cast<double>(n.requests), expected.link.requests,
                  0.03 * expected.link.requests);
      EXPECT_NEAR(r.time, expected.result.time, 0.03 * expected.result.time);
      EXPECT_GE(loop.stats().pipelined, loop.stats().cycles - 1);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Links, SimulatedNetworkEndToEndTest,
    ::testing::Values(
        // 15 ms each way, 5 ms of jitter, 3 % loss: about one answer in six past the 40 ms
        // deadline, some lost - each a stop at the deadline.
        Case{"sync", robot_bridge::LinkMode::kSync, eval::LinkMode::kSync,
             OneWay(0.015, 0.005, 0.03, false), true},
        // 50 ms each way, 10 ms of jitter, 1 % loss as TCP retransmission stalls.
        Case{"predictive", robot_bridge::LinkMode::kPredictive, eval::LinkMode::kPredictive,
             OneWay(0.05, 0.01, 0.01, true), false}),
    [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace mirage
