// End-to-end: the bridge's new link (docs/remote_planning.md) driving the simulated robot in
// real time through a real mirage-server behind a real TCP proxy that delays, jitters and
// stalls the connection. The kernel here has no netem qdisc, so the proxy is the network: it
// emulates one-way delay, jitter within TCP's byte order and retransmission stalls; it cannot
// emulate loss below TCP (SACK, congestion control), reordering on the wire or bandwidth limits
// (tests/support/tcp_delay_proxy.h). And the robot's own check against a server that answers
// "full speed ahead" whatever it sees.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/sim/barn_world.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "robot_bridge/async_planner.h"
#include "robot_bridge/control_loop.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/sim_robot.h"
#include "tests/support/barn_dir.h"
#include "tests/support/server_process.h"
#include "tests/support/tcp_delay_proxy.h"

namespace mirage {
namespace {

using robot_bridge::CycleReport;
using robot_bridge::CycleState;

sim::BarnWorld World(int index) { return testing::LoadTestWorld(index); }

std::unique_ptr<robot_bridge::SimRobot> Robot(int world) {
  robot_bridge::SimRobotOptions options;
  options.real_time = true;
  absl::StatusOr<std::unique_ptr<robot_bridge::SimRobot>> robot =
      robot_bridge::SimRobot::Create(World(world), options);
  EXPECT_TRUE(robot.ok()) << robot.status();
  return robot.ok() ? *std::move(robot) : nullptr;
}

robot_bridge::PlannerLinkOptions LinkOptions(const std::string& target) {
  robot_bridge::PlannerLinkOptions options;
  options.servers = {target};
  return options;
}

std::unique_ptr<robot_bridge::AsyncPlanner> Pool(const std::string& target, int workers) {
  const robot_bridge::PlannerLinkOptions options = LinkOptions(target);
  absl::StatusOr<std::unique_ptr<robot_bridge::AsyncPlanner>> pool =
      robot_bridge::AsyncPlanner::Create(
          [options] { return robot_bridge::PlannerLink::Create(options); }, workers);
  EXPECT_TRUE(pool.ok()) << pool.status();
  if (!pool.ok()) return nullptr;
  (*pool)->WaitForConnected(std::chrono::steady_clock::now() + std::chrono::seconds(5));
  return *std::move(pool);
}

// Runs 'loop' until the robot finishes or 'limit_s' of wall time.
std::vector<CycleReport> Drive(robot_bridge::ControlLoop* loop, double limit_s) {
  std::vector<CycleReport> reports;
  std::atomic<bool> stop{false};
  EXPECT_TRUE(loop->Run(stop,
                        [&](const CycleReport& r) {
                          reports.push_back(r);
                          if (r.wall_s > limit_s) stop = true;
                        })
                  .ok());
  return reports;
}

TEST(RemoteLinkEndToEndTest, ThePredictiveLinkDrivesToTheGoalOverASlowJitteryLink) {
  testing::ServerProcess server;
  std::string line;
  ASSERT_TRUE(server.Start(
      MIRAGE_SERVER_BINARY,
      {"--models", std::string(MIRAGE_SOURCE_DIR) + "/models", "--log-level", "warn"}, &line))
      << line;
  // 50 ms each way (a 100 ms round trip: twice the control period), 10 ms of jitter, and a
  // 200 ms retransmission stall on 1 % of the chunks.
  testing::TcpDelayProxy::Options wan;
  wan.delay = std::chrono::milliseconds(50);
  wan.jitter = std::chrono::milliseconds(10);
  wan.stall_probability = 0.01;
  wan.stall_duration = std::chrono::milliseconds(200);
  testing::TcpDelayProxy proxy(server.port(), wan);
  ASSERT_TRUE(proxy.Start());

  robot_bridge::ControlLoopConfig config;
  config.policy = "lfh-1.0";
  config.link_mode = robot_bridge::LinkMode::kPredictive;
  auto robot = Robot(1);
  auto link = robot_bridge::PlannerLink::Create(LinkOptions(proxy.target()));
  ASSERT_TRUE(link.ok());
  auto pool = Pool(proxy.target(), config.horizon.max_in_flight);
  ASSERT_NE(pool, nullptr);
  robot_bridge::ControlLoop loop(config, robot.get(), link->get(), pool.get());
  const std::vector<CycleReport> reports = Drive(&loop, 60.0);

  const sim::EpisodeResult& result = robot->result();
  EXPECT_TRUE(result.success) << "collision " << result.collision << " timeout " << result.timeout
                              << "; first stop: " << loop.stats().first_stop_reason;
  EXPECT_FALSE(result.collision);
  EXPECT_GE(loop.stats().pipelined, loop.stats().cycles - 3)
      << "every planning cycle on the new link";
  const double driving =
      static_cast<double>(loop.stats().driving) / static_cast<double>(loop.stats().cycles);
  EXPECT_GT(driving, 0.9) << "the robot drove instead of waiting for answers";
  const auto c = proxy.counters();
  std::printf(
      "measured: world 1 over 50 +- 10 ms each way, 1 %% stalls of 200 ms: %s in %.2f s (BARN), "
      "%lld cycles, %.1f %% driving, %lld stopped, round trip p50 %.1f ms p99 %.1f ms, onboard "
      "check slowed %lld and stopped %lld; proxy: %lld stalls, one-way delay %.1f .. %.1f ms\n",
      result.success ? "reached the goal" : "failed", result.time,
      static_cast<long long>(loop.stats().cycles), 100.0 * driving,
      static_cast<long long>(loop.stats().stopped), loop.RequestMsPercentile(50),
      loop.RequestMsPercentile(99), static_cast<long long>(loop.stats().onboard_slowed),
      static_cast<long long>(loop.stats().onboard_stopped),
      static_cast<long long>(c.to_server.stalls + c.to_client.stalls),
      static_cast<double>(c.to_server.held.min.count()) / 1e3,
      static_cast<double>(c.to_server.held.max.count()) / 1e3);
}

// A server that answers every Plan with full speed straight ahead, for 10 steps, whatever the
// scan says: the robot must not follow it into an obstacle.
class FullSpeedAhead final : public v1::Planner::Service {
 public:
  grpc::Status Plan(grpc::ServerContext*, const v1::PlanRequest* request,
                    v1::PlanResponse* response) override {
    response->mutable_cmd()->set_v(2.0);
    response->set_mode(v1::MODE_FOLLOW);
    const int steps = std::max<int>(1, static_cast<int>(request->lookahead().horizon_steps()));
    for (int k = 0; k < steps; ++k) response->add_horizon()->set_v(2.0);
    response->mutable_predicted_pose();  // "planned ahead" (from wherever the robot is)
    return grpc::Status::OK;
  }
};

TEST(RemoteLinkEndToEndTest, TheRobotsOwnCheckStopsAServerDrivingItIntoAnObstacle) {
  FullSpeedAhead service;
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  ASSERT_NE(server, nullptr);
  const std::string target = "127.0.0.1:" + std::to_string(port);

  robot_bridge::ControlLoopConfig config;
  config.link_mode = robot_bridge::LinkMode::kPredictive;
  auto robot = Robot(1);
  auto link = robot_bridge::PlannerLink::Create(LinkOptions(target));
  ASSERT_TRUE(link.ok());
  auto pool = Pool(target, config.horizon.max_in_flight);
  ASSERT_NE(pool, nullptr);
  robot_bridge::ControlLoop loop(config, robot.get(), link->get(), pool.get());
  Drive(&loop, 6.0);
  EXPECT_FALSE(robot->result().collision) << "the robot followed a remote command into an obstacle";
  EXPECT_GT(loop.stats().onboard_slowed + loop.stats().onboard_stopped, 0);
  EXPECT_GT(loop.stats().driving, 20) << "it drove: the check had commands to judge";
  std::printf("measured: full speed ahead for 6 s: no collision, slowed %lld, stopped %lld\n",
              static_cast<long long>(loop.stats().onboard_slowed),
              static_cast<long long>(loop.stats().onboard_stopped));
  server->Shutdown();
}

}  // namespace
}  // namespace mirage
