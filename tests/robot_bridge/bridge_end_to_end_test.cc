// End-to-end: the bridge's control loop driving the simulated robot through real mirage-server
// processes over gRPC (the real PlannerLink): the same outcome as the in-process evaluation,
// and the safety watchdog under faults, each measured (a killed server, a restarted one, a
// killed replica of three, a scan that stops arriving, a slow server).
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/eval/closed_loop.h"
#include "core/planning/planner_factory.h"
#include "core/sim/barn_world.h"
#include "robot_bridge/control_loop.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/sim_robot.h"
#include "tests/support/barn_dir.h"
#include "tests/support/server_process.h"
#include "tests/support/shipped_models.h"
#include "tests/support/tcp_delay_proxy.h"

namespace mirage {
namespace {

using robot_bridge::CycleReport;
using robot_bridge::CycleState;

sim::BarnWorld World(int index) { return testing::LoadTestWorld(index); }

class BridgeEndToEndTest : public ::testing::Test {
 protected:
  // Starts a server (on 'port', 0: any) and returns it.
  std::unique_ptr<testing::ServerProcess> StartServer(int port = 0) {
    auto server = std::make_unique<testing::ServerProcess>();
    std::string line;
    std::vector<std::string> args = {"--models", std::string(MIRAGE_SOURCE_DIR) + "/models",
                                     "--log-level", "warn"};
    if (port != 0) {
      args.push_back("--address");
      args.push_back("127.0.0.1:" + std::to_string(port));
    }
    EXPECT_TRUE(server->Start(MIRAGE_SERVER_BINARY, args, &line)) << line;
    return server;
  }

  static std::unique_ptr<robot_bridge::PlannerLink> Link(const std::vector<std::string>& servers) {
    robot_bridge::PlannerLinkOptions options;
    options.servers = servers;
    absl::StatusOr<std::unique_ptr<robot_bridge::PlannerLink>> link =
        robot_bridge::PlannerLink::Create(options);
    EXPECT_TRUE(link.ok()) << link.status();
    if (!link.ok()) return nullptr;
    // As mirage-bridge does before it drives (servers.connect_timeout_s).
    (*link)->WaitForConnected(std::chrono::steady_clock::now() + std::chrono::seconds(2));
    return *std::move(link);
  }

  static std::unique_ptr<robot_bridge::SimRobot> Robot(int world, bool real_time,
                                                       double scan_dropout_after_s = -1.0) {
    robot_bridge::SimRobotOptions options;
    options.real_time = real_time;
    options.scan_dropout_after_s = scan_dropout_after_s;
    absl::StatusOr<std::unique_ptr<robot_bridge::SimRobot>> robot =
        robot_bridge::SimRobot::Create(World(world), options);
    EXPECT_TRUE(robot.ok()) << robot.status();
    return robot.ok() ? *std::move(robot) : nullptr;
  }

  // Runs the loop on its own thread; every report is kept.
  struct Drive {
    std::vector<CycleReport> reports;
    std::atomic<bool> stop{false};
    std::thread thread;
    std::mutex mutex;
    void Start(robot_bridge::ControlLoop* loop) {
      thread = std::thread([this, loop] {
        EXPECT_TRUE(loop->Run(stop,
                              [this](const CycleReport& r) {
                                std::lock_guard<std::mutex> lock(mutex);
                                reports.push_back(r);
                              })
                        .ok());
      });
    }
    void Join() {
      if (thread.joinable()) thread.join();
    }
    double WallNow() {
      std::lock_guard<std::mutex> lock(mutex);
      return reports.empty() ? 0.0 : reports.back().wall_s;
    }
    // The first report at or after wall time 't' in 'state', if any.
    std::optional<CycleReport> FirstAfter(double t, CycleState state) {
      std::lock_guard<std::mutex> lock(mutex);
      for (const CycleReport& r : reports) {
        if (r.wall_s >= t && r.state == state) return r;
      }
      return std::nullopt;
    }
  };
};

TEST_F(BridgeEndToEndTest, ReachesTheGoalWithTheSameOutcomeAsTheInProcessEvaluation) {
  auto server = StartServer();
  const auto model = testing::LoadShippedModel("lfh-1.0");
  absl::StatusOr<std::unique_ptr<planning::Planner>> planner =
      planning::MakeModelPlanner(model, planning::PlannerConfig{});
  ASSERT_TRUE(planner.ok()) << planner.status();
  for (int world : {1, 50, 151}) {
    SCOPED_TRACE(absl::StrCat("world ", world));
    const eval::RunRecord in_process =
        eval::RunClosedLoop(World(world), **planner, eval::ClosedLoopConfig{}, 1);
    auto robot = Robot(world, false);
    auto link = Link({server->target()});
    robot_bridge::ControlLoopConfig config;
    config.policy = "lfh-1.0";
    // The simulated robot waits for each answer: a generous deadline, so the comparison does not
    // depend on the machine's load (one request over 50 ms was seen under ASan in CI).
    config.request_timeout_s = 2.0;
    // The simulated robot enforces the same acceleration limits itself. The bridge's own clamp
    // (from the measured velocity, one period ahead) is the same in exact arithmetic but rounds
    // differently in the last bit, which a closed loop amplifies over a run; for a bit-exact
    // comparison the bridge leaves the limiting to the robot here.
    config.limits.linear_accel = 1e9;
    config.limits.angular_accel = 1e9;
    robot_bridge::ControlLoop loop(config, robot.get(), link.get());
    std::atomic<bool> stop{false};
    ASSERT_TRUE(loop.Run(stop).ok());
    const sim::EpisodeResult& r = robot->result();
    EXPECT_TRUE(r.success);
    EXPECT_EQ(r.success, in_process.result.success);
    EXPECT_EQ(r.collision, in_process.result.collision);
    EXPECT_EQ(loop.stats().request_errors, 0);
    EXPECT_NEAR(r.time, in_process.result.time, 1e-9);
    ASSERT_EQ(r.trajectory.size(), in_process.result.trajectory.size());
    EXPECT_EQ(r.trajectory.back().x, in_process.result.trajectory.back().x);
    EXPECT_EQ(r.trajectory.back().y, in_process.result.trajectory.back().y);
  }
}

TEST_F(BridgeEndToEndTest, KilledServerStopsTheRobotWithin200MsAndARestartResumesIt) {
  auto server = StartServer();
  const int port = server->port();
  auto robot = Robot(1, true);
  auto link = Link({server->target()});
  robot_bridge::ControlLoopConfig config;
  config.policy = "hlsd-1.0";
  robot_bridge::ControlLoop loop(config, robot.get(), link.get());
  Drive drive;
  drive.Start(&loop);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_TRUE(drive.FirstAfter(1.0, CycleState::kDriving).has_value());
  const double killed_at = drive.WallNow();
  server.reset();  // SIGKILL
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  const std::optional<CycleReport> stop = drive.FirstAfter(killed_at, CycleState::kStopped);
  ASSERT_TRUE(stop.has_value()) << "no safety stop after the server died";
  // The kill came within one cycle after 'killed_at'.
  EXPECT_LE(stop->wall_s - killed_at, 0.2 + 0.05);
  std::printf("measured: server killed -> zero command within %.0f ms (%s)\n",
              (stop->wall_s - killed_at) * 1e3, stop->reason.c_str());
  EXPECT_EQ(stop->command.v, 0.0);
  EXPECT_EQ(stop->command.w, 0.0);
  EXPECT_NE(stop->reason.find("server"), std::string::npos) << stop->reason;
  // Restarted on the same port: the robot drives on to the goal.
  server = StartServer(port);
  const double restarted_at = drive.WallNow();
  drive.Join();
  EXPECT_TRUE(drive.FirstAfter(restarted_at, CycleState::kDriving).has_value());
  EXPECT_TRUE(robot->result().success);
  EXPECT_GE(loop.stats().stop_events, 1);
}

TEST_F(BridgeEndToEndTest, OneOfThreeReplicasKilledMissesAtMostOneCycle) {
  std::vector<std::unique_ptr<testing::ServerProcess>> servers;
  std::vector<std::string> targets;
  for (int i = 0; i < 3; ++i) {
    servers.push_back(StartServer());
    targets.push_back(servers.back()->target());
  }
  auto robot = Robot(1, true);
  auto link = Link(targets);
  robot_bridge::ControlLoopConfig config;
  config.policy = "hlsd-1.0";
  robot_bridge::ControlLoop loop(config, robot.get(), link.get());
  Drive drive;
  drive.Start(&loop);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  servers[1].reset();  // SIGKILL
  drive.Join();
  EXPECT_TRUE(robot->result().success);
  EXPECT_LE(loop.stats().stopped, 1) << loop.stats().first_stop_reason;
  std::printf("measured: one of three replicas killed -> %lld missed cycles of %lld\n",
              static_cast<long long>(loop.stats().stopped),
              static_cast<long long>(loop.stats().cycles));
}

TEST_F(BridgeEndToEndTest, AScanThatStopsArrivingStopsTheRobotWithin200Ms) {
  auto server = StartServer();
  auto robot = Robot(1, true, /*scan_dropout_after_s=*/2.0);
  auto link = Link({server->target()});
  robot_bridge::ControlLoopConfig config;
  config.policy = "hlsd-1.0";
  robot_bridge::ControlLoop loop(config, robot.get(), link.get());
  Drive drive;
  drive.Start(&loop);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  drive.stop = true;
  drive.Join();
  // Robot time: the last scan is stamped 2.0 s; the robot must be stopped by 2.2 s.
  const CycleReport* first_stop = nullptr;
  for (const CycleReport& r : drive.reports) {
    if (r.state == CycleState::kStopped) {
      first_stop = &r;
      break;
    }
    EXPECT_EQ(r.state, CycleState::kDriving) << "t = " << r.t;
  }
  ASSERT_NE(first_stop, nullptr);
  EXPECT_GT(first_stop->t, 2.0);
  EXPECT_LE(first_stop->t, 2.2 + 1e-6);
  EXPECT_NE(first_stop->reason.find("scan stale"), std::string::npos) << first_stop->reason;
  std::printf("measured: last scan at 2.000 s -> stopped at %.3f s (%s)\n", first_stop->t,
              first_stop->reason.c_str());
  for (const CycleReport& r : drive.reports) {
    if (r.t >= first_stop->t) {
      EXPECT_EQ(r.state, CycleState::kStopped);
      EXPECT_EQ(r.command.v, 0.0);
    }
  }
}

TEST_F(BridgeEndToEndTest, ASlowServerStopsTheRobotInsteadOfSendingStaleCommands) {
  auto server = StartServer();
  testing::TcpDelayProxy slow(server->port(), std::chrono::milliseconds(100));
  ASSERT_TRUE(slow.Start());
  auto robot = Robot(1, true);
  auto link = Link({slow.target()});
  robot_bridge::ControlLoopConfig config;
  config.policy = "hlsd-1.0";
  robot_bridge::ControlLoop loop(config, robot.get(), link.get());
  Drive drive;
  drive.Start(&loop);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  drive.stop = true;
  drive.Join();
  ASSERT_GT(drive.reports.size(), 10u);
  for (const CycleReport& r : drive.reports) {
    EXPECT_NE(r.state, CycleState::kDriving) << "a command older than the deadline was used";
    EXPECT_EQ(r.command.v, 0.0);
    EXPECT_LE(r.request_ms,
              1000.0 / config.rate_hz * config.deadline_fraction + 25.0);  // scheduling slack
  }
  EXPECT_NE(loop.stats().first_stop_reason.find("DEADLINE_EXCEEDED"), std::string::npos)
      << loop.stats().first_stop_reason;
}

// request_timeout_s: a simulated robot that waits for its answers is driven through a server
// slower than the default deadline (40 ms) with no stop, exactly as through a fast one.
TEST_F(BridgeEndToEndTest, ARequestTimeoutPastTheSlowServersDelayDrivesThroughIt) {
  auto server = StartServer();
  testing::TcpDelayProxy slow(server->port(), std::chrono::milliseconds(25));  // each way
  ASSERT_TRUE(slow.Start());
  robot_bridge::ControlLoopConfig config;
  config.policy = "hlsd-1.0";
  config.request_timeout_s = 2.0;
  constexpr int kCycles = 40;
  std::vector<std::vector<CycleReport>> runs;
  for (const std::string& target : {server->target(), slow.target()}) {
    auto robot = Robot(1, false);
    auto link = Link({target});
    robot_bridge::ControlLoop loop(config, robot.get(), link.get());
    std::atomic<bool> stop{false};
    std::vector<CycleReport> reports;
    ASSERT_TRUE(loop.Run(stop,
                         [&](const CycleReport& r) {
                           reports.push_back(r);
                           if (reports.size() == kCycles) stop = true;
                         })
                    .ok());
    EXPECT_EQ(loop.stats().stopped, 0) << target << ": " << loop.stats().first_stop_reason;
    runs.push_back(std::move(reports));
  }
  ASSERT_EQ(runs[0].size(), static_cast<size_t>(kCycles));
  ASSERT_EQ(runs[1].size(), runs[0].size());
  for (size_t k = 0; k < runs[0].size(); ++k) {
    EXPECT_EQ(runs[1][k].state, CycleState::kDriving) << "cycle " << k;
    EXPECT_EQ(runs[1][k].command.v, runs[0][k].command.v) << "cycle " << k;
    EXPECT_EQ(runs[1][k].command.w, runs[0][k].command.w) << "cycle " << k;
    EXPECT_GE(runs[1][k].request_ms, 50.0) << "cycle " << k << " went past the delay";
  }
}

}  // namespace
}  // namespace mirage
