// The bridge's link to its planning servers, against real mirage-server processes on port 0:
// round-robin, failover when a replica is killed, stalls behind a slow network, drains, or
// answers an error of the request's own; unary and stream mode alike.
#include "robot_bridge/planner_link.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mirage/v1/planner_service.grpc.pb.h"
#include "proto/convert/plan_request.h"
#include "tests/support/sanitizers.h"
#include "tests/support/server_process.h"
#include "tests/support/tcp_delay_proxy.h"

namespace mirage {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Sanitized builds (the servers too) run several times slower: their clock is scaled.
constexpr int kSlow = testing::kSanitizerSlowdown;
constexpr milliseconds kPeriod(50 * kSlow);    // the control loop at 20 Hz
constexpr milliseconds kDeadline(50 * kSlow);  // each cycle's request
constexpr milliseconds kLate(20 * kSlow);      // slack past a deadline: 2 cores shared with builds
constexpr milliseconds kSetUp(1000);           // the deadline of the runs before a fault

double Ms(Clock::duration d) {
  return static_cast<double>(std::chrono::duration_cast<std::chrono::microseconds>(d).count()) /
         1e3;
}

v1::PlanRequest Request(double goal_y, const std::string& policy = "hlsd-1.0") {
  planning::Scan scan{geometry::LidarSpec::Ust10lx(30.0), std::vector<float>(720)};
  for (int i = 0; i < 720; ++i) scan.ranges[i] = 0.6f + 0.003f * static_cast<float>((i * 7) % 150);
  v1::PlanRequest r;
  r.set_policy(policy);
  proto_convert::ToLaserScan(scan, r.mutable_scan());
  r.mutable_goal()->mutable_robot_frame()->set_x(4.0);
  r.mutable_goal()->mutable_robot_frame()->set_y(goal_y);
  r.mutable_velocity()->set_v(0.4);
  return r;
}

struct Cycle {
  absl::Status status;
  std::string server;  // who answered
  Clock::duration took{};
};

// Parameter: stream mode.
class PlannerLinkTest : public ::testing::TestWithParam<bool> {
 protected:
  void StartReplicas(int n) {
    for (int i = 0; i < n; ++i) {
      servers_.push_back(std::make_unique<testing::ServerProcess>());
      std::string line;
      ASSERT_TRUE(servers_.back()->Start(
          MIRAGE_SERVER_BINARY, {"--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line))
          << line;
      Warm(servers_.back()->target());
    }
  }
  // One request straight to 'target', so the timed cycles do not meet a cold server (its first
  // answer takes several times longer, much more under sanitizers).
  static void Warm(const std::string& target) {
    auto stub =
        v1::Planner::NewStub(grpc::CreateChannel(target, grpc::InsecureChannelCredentials()));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::PlanResponse response;
    EXPECT_TRUE(stub->Plan(&context, Request(0.0), &response).ok()) << target;
  }
  std::vector<std::string> Targets() const {
    std::vector<std::string> t;
    for (const auto& s : servers_) t.push_back(s->target());
    return t;
  }
  int IndexOf(const std::string& target) const {
    for (size_t i = 0; i < servers_.size(); ++i) {
      if (servers_[i]->target() == target) return static_cast<int>(i);
    }
    return -1;
  }

  std::unique_ptr<robot_bridge::PlannerLink> Link(const std::vector<std::string>& targets) {
    robot_bridge::PlannerLinkOptions options;
    options.servers = targets;
    options.stream = GetParam();
    options.backoff_initial_s = 0.05;
    options.backoff_max_s = 0.4;
    absl::StatusOr<std::unique_ptr<robot_bridge::PlannerLink>> link =
        robot_bridge::PlannerLink::Create(options);
    EXPECT_TRUE(link.ok()) << link.status();
    return link.ok() ? *std::move(link) : nullptr;
  }

  // 'count' control cycles at 20 Hz, each request with 'deadline' (the faults' runs: 50 ms; the
  // runs that set the scene before a fault: long, as a loaded machine may stall for a cycle).
  static std::vector<Cycle> Run(robot_bridge::PlannerLink* link, int count,
                                milliseconds deadline = kDeadline) {
    std::vector<Cycle> cycles;
    Clock::time_point start = Clock::now();
    for (int k = 0; k < count; ++k) {
      const Clock::time_point t0 = Clock::now();
      absl::StatusOr<v1::PlanResponse> r = link->Plan(Request(0.3), t0 + deadline);
      Cycle c;
      c.took = Clock::now() - t0;
      c.status = r.status();
      if (r.ok()) c.server = link->last_server();
      cycles.push_back(c);
      start += kPeriod;
      std::this_thread::sleep_until(start);
    }
    return cycles;
  }
  static int Failed(const std::vector<Cycle>& cycles, size_t from = 0) {
    int failed = 0;
    for (size_t k = from; k < cycles.size(); ++k) failed += cycles[k].status.ok() ? 0 : 1;
    return failed;
  }
  static Clock::duration Slowest(const std::vector<Cycle>& cycles) {
    Clock::duration slowest{};
    for (const Cycle& c : cycles) slowest = std::max(slowest, c.took);
    return slowest;
  }
  const char* Mode() const { return GetParam() ? "stream" : "unary"; }

  std::vector<std::unique_ptr<testing::ServerProcess>> servers_;
};

TEST_P(PlannerLinkTest, AnswersEqualADirectCall) {
  StartReplicas(3);
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  EXPECT_EQ(link->last_server(), "");
  auto channel = grpc::CreateChannel(servers_[1]->target(), grpc::InsecureChannelCredentials());
  std::unique_ptr<v1::Planner::Stub> stub = v1::Planner::NewStub(channel);
  for (const char* policy : {"hlsd-1.0", "lfh-0.4", "dwa"}) {
    for (double gy : {-2.0, 0.0, 1.5}) {
      const v1::PlanRequest request = Request(gy, policy);
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
      v1::PlanResponse want;
      ASSERT_TRUE(stub->Plan(&context, request, &want).ok());
      absl::StatusOr<v1::PlanResponse> got =
          link->Plan(request, Clock::now() + std::chrono::seconds(10));
      ASSERT_TRUE(got.ok()) << got.status();
      EXPECT_EQ(got->cmd().v(), want.cmd().v()) << policy << " " << gy;
      EXPECT_EQ(got->cmd().w(), want.cmd().w()) << policy << " " << gy;
      EXPECT_EQ(got->mode(), want.mode());
      EXPECT_EQ(got->planner_state(), want.planner_state());
      EXPECT_EQ(got->model_version(), want.model_version());
      EXPECT_NE(IndexOf(link->last_server()), -1);
    }
  }
}

TEST_P(PlannerLinkTest, UnarySpreadsOverTheReplicasAndAStreamStaysOnOne) {
  StartReplicas(3);
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  std::map<std::string, int> answered;
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(link->Plan(Request(0.3), Clock::now() + std::chrono::seconds(5)).ok());
    ++answered[link->last_server()];
  }
  const robot_bridge::PlannerLinkStats stats = link->stats();
  EXPECT_EQ(stats.requests, 30);
  EXPECT_EQ(stats.retries, 0);
  EXPECT_EQ(stats.failed, 0);
  ASSERT_EQ(stats.replicas.size(), 3u);
  if (GetParam()) {
    ASSERT_EQ(answered.size(), 1u);
    EXPECT_EQ(stats.replicas[IndexOf(answered.begin()->first)].sessions, 1);
  } else {
    for (const std::string& t : Targets()) EXPECT_EQ(answered[t], 10) << t;
  }
}

TEST_P(PlannerLinkTest, AKilledReplicaCostsAtMostOneCycleAndIsUsedAgainOnceRestarted) {
  StartReplicas(3);
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  ASSERT_EQ(Failed(Run(link.get(), 10, kSetUp)), 0);
  // The replica the next cycle goes to: the stream's, or the next in the round-robin.
  const int victim = (IndexOf(link->last_server()) + (GetParam() ? 0 : 1)) % 3;
  const int port = servers_[victim]->port();
  servers_[victim]->Signal(SIGKILL);
  const std::vector<Cycle> after = Run(link.get(), 40);
  EXPECT_LE(Failed(after), 1);
  EXPECT_EQ(Failed(after, 1), 0) << "every cycle after the first is answered";
  for (const Cycle& c : after) {
    EXPECT_NE(c.server, servers_[victim]->target());
    EXPECT_LE(c.took, kDeadline + kLate);
  }
  std::printf(
      "[measured] %s, SIGKILL of 1 of 3: failed cycles %d of 40, failover cycle %.2f ms, "
      "slowest %.2f ms, retries %lld\n",
      Mode(), Failed(after), Ms(after[0].took), Ms(Slowest(after)),
      static_cast<long long>(link->stats().retries));

  testing::ServerProcess restarted;
  std::string line;
  ASSERT_TRUE(restarted.Start(MIRAGE_SERVER_BINARY,
                              {"--address", "127.0.0.1:" + std::to_string(port), "--models",
                               std::string(MIRAGE_SOURCE_DIR) + "/models"},
                              &line))
      << line;
  Warm(servers_[victim]->target());
  std::this_thread::sleep_for(milliseconds(500));  // past the longest backoff (0.4 s)
  const std::string target = servers_[victim]->target();
  std::vector<Cycle> again;
  if (GetParam()) {
    // The session stays where it works; once the other two are gone it must come back.
    for (int i = 0; i < 3; ++i) {
      if (i != victim) servers_[i]->Signal(SIGKILL);
    }
    again = Run(link.get(), 20);
    // The session's replica and the third die at once and the restarted server answers its
    // first requests cold: up to two cycles may fail (seen under load), none after the third.
    EXPECT_LE(Failed(again), 2);
    EXPECT_EQ(Failed(again, 3), 0);
    EXPECT_EQ(again.back().server, target);
  } else {
    again = Run(link.get(), 20);
    EXPECT_EQ(Failed(again), 0);
    int on_restarted = 0;
    for (const Cycle& c : again) on_restarted += c.server == target ? 1 : 0;
    EXPECT_GE(on_restarted, 5) << "the round-robin takes the restarted replica back";
  }
  EXPECT_GE(link->stats().replicas[victim].failovers, 1);
  std::printf("[measured] %s, restarted replica: failed cycles %d of 20, slowest %.2f ms\n", Mode(),
              Failed(again), Ms(Slowest(again)));
}

// A replica that hangs (SIGSTOP: connected, silent) costs its attempt's share of a cycle.
TEST_P(PlannerLinkTest, AHungReplicaCostsAShareOfACycleNotTheCycle) {
  StartReplicas(3);
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  ASSERT_EQ(Failed(Run(link.get(), 10, kSetUp)), 0);
  const int victim = (IndexOf(link->last_server()) + (GetParam() ? 0 : 1)) % 3;
  servers_[victim]->Signal(SIGSTOP);
  std::this_thread::sleep_for(milliseconds(50));  // every thread of it stopped
  const std::vector<Cycle> after = Run(link.get(), 40);
  servers_[victim]->Signal(SIGCONT);
  EXPECT_EQ(Failed(after), 0);
  for (const Cycle& c : after) {
    EXPECT_NE(c.server, servers_[victim]->target());
    EXPECT_LE(c.took, kDeadline + kLate);
  }
  EXPECT_GE(after[0].took, kDeadline / 3 - milliseconds(1)) << "the first cycle waited its share";
  std::printf(
      "[measured] %s, SIGSTOP of 1 of 3: failed cycles %d of 40, failover cycle %.2f ms, "
      "slowest %.2f ms, %lld attempts on the hung one\n",
      Mode(), Failed(after), Ms(after[0].took), Ms(Slowest(after)),
      static_cast<long long>(link->stats().replicas[victim].attempts));
}

// The bridge's start (servers.connect_timeout_s): the reachable replicas are counted as soon as
// they are connected; one where nothing listens costs the wait's deadline, not more.
TEST_P(PlannerLinkTest, WaitForConnectedCountsTheReachableReplicasByItsDeadline) {
  StartReplicas(3);
  {
    std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
    ASSERT_NE(link, nullptr);
    const Clock::time_point t0 = Clock::now();
    EXPECT_EQ(link->WaitForConnected(t0 + std::chrono::seconds(10)), 3);
    EXPECT_LT(Clock::now() - t0, std::chrono::seconds(2)) << "returns once all are connected";
    ASSERT_EQ(Failed(Run(link.get(), 3)), 0) << "the first cycles, within their deadlines";
  }
  EXPECT_EQ(servers_[1]->Stop(), 0);  // its port closed: nothing listens there
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  const milliseconds wait(300 * kSlow);
  const Clock::time_point t0 = Clock::now();
  EXPECT_EQ(link->WaitForConnected(t0 + wait), 2);
  const Clock::duration took = Clock::now() - t0;
  EXPECT_GE(took, wait - milliseconds(5));
  EXPECT_LE(took, wait + kLate);
  std::printf("[measured] %s, connect with 1 of 3 down: %.2f ms for a %lld ms wait\n", Mode(),
              Ms(took), static_cast<long long>(wait.count()));
}

TEST_P(PlannerLinkTest, WithEveryReplicaDownEachCycleFailsByItsDeadline) {
  StartReplicas(3);
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  ASSERT_EQ(Failed(Run(link.get(), 3, kSetUp)), 0);
  for (auto& s : servers_) s->Signal(SIGKILL);
  const std::vector<Cycle> cycles = Run(link.get(), 20);
  for (const Cycle& c : cycles) {
    EXPECT_TRUE(absl::IsUnavailable(c.status) || absl::IsDeadlineExceeded(c.status)) << c.status;
    EXPECT_LE(c.took, kDeadline + kLate);
  }
  const robot_bridge::PlannerLinkStats stats = link->stats();
  for (const robot_bridge::ReplicaStats& r : stats.replicas) {
    EXPECT_GE(r.failures, 1) << r.server << " is tried while all are down";
  }
  std::printf("[measured] %s, all down: slowest failed cycle %.2f ms\n", Mode(),
              Ms(Slowest(cycles)));
}

TEST_P(PlannerLinkTest, ASlowReplicaIsAbandonedWithinTheDeadline) {
  StartReplicas(2);
  testing::TcpDelayProxy proxy(servers_[0]->port(), milliseconds(0));
  ASSERT_TRUE(proxy.Start());
  std::unique_ptr<robot_bridge::PlannerLink> link = Link({proxy.target(), servers_[1]->target()});
  ASSERT_NE(link, nullptr);
  ASSERT_EQ(Failed(Run(link.get(), 4, kSetUp)), 0);
  proxy.set_delay(milliseconds(200 * kSlow));  // the network to replica 0 turns slow
  const std::vector<Cycle> cycles = Run(link.get(), 20);
  EXPECT_EQ(Failed(cycles), 0);
  for (const Cycle& c : cycles) {
    EXPECT_EQ(c.server, servers_[1]->target());
    EXPECT_LE(c.took, kDeadline + kLate);
  }
  EXPECT_GE(link->stats().replicas[0].failures, 1);
  std::printf(
      "[measured] %s, a 200 ms replica beside a fast one: first cycle %.2f ms, slowest "
      "%.2f ms, %lld attempts on the slow one\n",
      Mode(), Ms(cycles[0].took), Ms(Slowest(cycles)),
      static_cast<long long>(link->stats().replicas[0].attempts));

  // Only the slow one: DEADLINE_EXCEEDED, by the deadline.
  std::unique_ptr<robot_bridge::PlannerLink> slow = Link({proxy.target()});
  ASSERT_NE(slow, nullptr);
  for (const Cycle& c : Run(slow.get(), 5)) {
    EXPECT_TRUE(absl::IsDeadlineExceeded(c.status)) << c.status;
    EXPECT_LE(c.took, kDeadline + kLate);
    EXPECT_GE(c.took, kDeadline - milliseconds(2));
  }
  proxy.Stop();
}

TEST_P(PlannerLinkTest, ADrainingReplicaHandsOverWithoutAFailedCycle) {
  StartReplicas(3);
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  ASSERT_EQ(Failed(Run(link.get(), 5, kSetUp)), 0);
  const int victim = IndexOf(link->last_server());
  ASSERT_GE(victim, 0);
  servers_[victim]->Signal(SIGTERM);  // a stream is open on it in stream mode
  const std::vector<Cycle> cycles = Run(link.get(), 20);
  EXPECT_EQ(Failed(cycles), 0);
  for (size_t k = 2; k < cycles.size(); ++k) {
    EXPECT_NE(cycles[k].server, servers_[victim]->target()) << "cycle " << k;
  }
  EXPECT_EQ(servers_[victim]->Stop(), 0) << "drained and exited";
  std::printf(
      "[measured] %s, SIGTERM of the serving replica: failed cycles %d of 20, slowest "
      "%.2f ms\n",
      Mode(), Failed(cycles), Ms(Slowest(cycles)));
}

TEST_P(PlannerLinkTest, ARequestsOwnErrorIsTheAnswerWithoutTryingOthers) {
  StartReplicas(3);
  std::unique_ptr<robot_bridge::PlannerLink> link = Link(Targets());
  ASSERT_NE(link, nullptr);
  ASSERT_TRUE(link->Plan(Request(0.3), Clock::now() + std::chrono::seconds(5)).ok());
  const std::string first = link->last_server();
  absl::StatusOr<v1::PlanResponse> r =
      link->Plan(Request(0.3, "no-such-policy"), Clock::now() + std::chrono::seconds(5));
  EXPECT_TRUE(absl::IsNotFound(r.status())) << r.status();
  EXPECT_NE(r.status().message().find("no-such-policy"), std::string::npos) << r.status();
  robot_bridge::PlannerLinkStats stats = link->stats();
  int64_t attempts = 0;
  for (const robot_bridge::ReplicaStats& s : stats.replicas) {
    attempts += s.attempts;
    EXPECT_EQ(s.failures, 0);
    EXPECT_FALSE(s.down);
  }
  EXPECT_EQ(attempts, 2);
  EXPECT_EQ(stats.retries, 0);
  EXPECT_EQ(stats.failed, 1);
  ASSERT_TRUE(link->Plan(Request(0.3), Clock::now() + std::chrono::seconds(5)).ok());
  if (GetParam()) {
    EXPECT_EQ(link->last_server(), first) << "the stream's replica is kept";
  }
}

std::string ModeName(const ::testing::TestParamInfo<bool>& param) {
  return param.param ? "Stream" : "Unary";
}

INSTANTIATE_TEST_SUITE_P(Modes, PlannerLinkTest, ::testing::Values(false, true), ModeName);

TEST(PlannerLinkCreateTest, RefusesBadOptions) {
  robot_bridge::PlannerLinkOptions options;
  EXPECT_TRUE(absl::IsInvalidArgument(robot_bridge::PlannerLink::Create(options).status()));
  options.servers = {"127.0.0.1:1"};
  options.channel.cert_file = "client.crt";  // without its key
  EXPECT_TRUE(absl::IsInvalidArgument(robot_bridge::PlannerLink::Create(options).status()));
  options.channel.cert_file.clear();
  options.backoff_max_s = 0.01;  // below the initial backoff
  EXPECT_TRUE(absl::IsInvalidArgument(robot_bridge::PlannerLink::Create(options).status()));
  options.backoff_max_s = 1.0;
  // A server that is not there: created all the same (channels connect lazily).
  absl::StatusOr<std::unique_ptr<robot_bridge::PlannerLink>> link =
      robot_bridge::PlannerLink::Create(options);
  ASSERT_TRUE(link.ok());
  EXPECT_TRUE(absl::IsUnavailable(
      (*link)->Plan(Request(0.0), Clock::now() + std::chrono::seconds(1)).status()));
}

}  // namespace
}  // namespace mirage
