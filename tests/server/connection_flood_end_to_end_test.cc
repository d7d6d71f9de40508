// End-to-end: floods of connections against a real mirage-server, and gRPC's ResourceQuota
// (limits.memory_quota_bytes, limits.max_threads) bounding what they cost it, while other
// clients on connections of their own keep being served. Loopback only; each flood is bounded
// in connections (the open-file limit) and in time (seconds). The server's RSS and threads are
// read from /proc. DISABLED_MeasureCosts is the measurement behind the defaults.
#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mirage/v1/planner_service.grpc.pb.h"
#include "tests/support/flood_clients.h"
#include "tests/support/half_sent_calls.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/process_stats.h"
#include "tests/support/sanitizers.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::ChildRunning;
using testing::HalfSentCalls;
using testing::PeakSampler;
using testing::ProcStatus;
using testing::RaiseFileLimit;
using testing::RssBytes;
using testing::SyncServerThreads;
using testing::flood::Connection;
using testing::flood::Flood;
using testing::flood::In;
using testing::flood::InKiB;
using testing::flood::InMiB;
using testing::flood::kMiB;
using testing::flood::Outcomes;
using testing::flood::SteadyClient;

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atoi(v) : fallback;
}

class ConnectionFloodEndToEndTest : public ::testing::Test {
 protected:
  // A server with 'limits' (a textproto limits block's body).
  void Start(testing::ServerProcess* server, const std::string& limits) {
    const std::string config = dir_.path() + "/server.textproto";
    std::ofstream(config) << "limits { " << limits << " }\n";
    std::string line;
    ASSERT_TRUE(server->Start(MIRAGE_SERVER_BINARY,
                              {"--config", config, "--log-level", "warn", "--models",
                               std::string(MIRAGE_SOURCE_DIR) + "/models"},
                              &line))
        << line;
    pid_ = ChildRunning(MIRAGE_SERVER_BINARY);
    ASSERT_GT(pid_, 0) << "cannot find the server's pid";
  }

  testing::ScopedTestDir dir_;
  pid_t pid_ = -1;
};

// One Plan call on a new connection; its status.
grpc::Status PlanOnNewConnection(const std::string& target, int id, milliseconds deadline) {
  auto stub = v1::Planner::NewStub(Connection(target, id));
  grpc::ClientContext context;
  context.set_deadline(In(deadline));
  context.set_wait_for_ready(true);
  v1::PlanResponse response;
  return stub->Plan(&context, testing::OpenPlanRequest("hlsd-1.0"), &response);
}

// After a flood: a Plan call on a new connection, a PlanStream session (its place among
// max_streams is free again) and a synchronous call (its thread is free again) are served.
void ExpectServiceAsBefore(const std::string& target) {
  const milliseconds patience(5000 * testing::kSanitizerSlowdown);
  const grpc::Status plan = PlanOnNewConnection(target, 100, patience);
  EXPECT_TRUE(plan.ok()) << plan.error_message();
  bool session_ok = false;
  for (const auto until = Clock::now() + patience; !session_ok && Clock::now() < until;) {
    auto stub = v1::Planner::NewStub(Connection(target, 101));
    grpc::ClientContext context;
    context.set_deadline(In(patience));
    auto stream = stub->PlanStream(&context);
    v1::PlanResponse response;
    session_ok = stream->Write(testing::OpenPlanRequest("hlsd-1.0")) && stream->Read(&response);
    stream->WritesDone();
    session_ok = stream->Finish().ok() && session_ok;
    if (!session_ok) std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_TRUE(session_ok) << "no PlanStream session after the flood";
  bool list_ok = false;
  for (const auto until = Clock::now() + patience; !list_ok && Clock::now() < until;) {
    auto stub = v1::Planner::NewStub(Connection(target, 102));
    grpc::ClientContext context;
    context.set_deadline(In(patience));
    v1::ListPoliciesResponse policies;
    list_ok = stub->ListPolicies(&context, v1::ListPoliciesRequest(), &policies).ok() &&
              policies.policies_size() > 0;
    if (!list_ok) std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_TRUE(list_ok) << "no ListPolicies after the flood";
}

// Runs 'clients' SteadyClients (connected before the flood) around 'flood'; expects each
// cycle of each answered within 'deadline'.
template <typename Flood>
void ExpectSteadyClientsServedDuring(const std::string& target, int clients, milliseconds deadline,
                                     Flood flood) {
  std::vector<std::unique_ptr<SteadyClient>> steady;
  for (int i = 0; i < clients; ++i) {
    steady.push_back(std::make_unique<SteadyClient>(target, i, deadline));
    ASSERT_TRUE(steady.back()->Connect());
  }
  for (auto& client : steady) client->Start();
  flood();
  for (auto& client : steady) client->Stop();
  for (size_t i = 0; i < steady.size(); ++i) {
    const Outcomes& o = steady[i]->cycles();
    std::printf("steady client %zu: cycles %s slowest %ld ms; attempts retried: %s\n", i,
                o.Summary().c_str(), steady[i]->slowest_ms(),
                steady[i]->attempts_failed().Summary().c_str());
    EXPECT_GT(o.count(grpc::StatusCode::OK), 10) << "client " << i;
    EXPECT_EQ(o.count(grpc::StatusCode::OK), o.total()) << "client " << i << ": " << o.Summary();
  }
}

// Memory. The flood: 400 connections, each with 4 Plan calls whose 1 MiB request stops after
// 128 KiB (raw HTTP/2: 200 MiB the server must hold until the calls end), held for 2 s,
// against a 32 MiB quota. Without a quota the same flood took the server from 36 to 267 MiB
// (all 200 MiB accepted in 1.2 s; DISABLED_MeasureCosts, MIRAGE_FLOOD_HALF=4). Meanwhile 4
// well-behaved clients on connections of their own call Plan every 20 ms.
//
// What it shows: the server's RSS stays under base + 2 x quota + 32 MiB (the factor 2 covers
// what gRPC does not count: the calls' and connections' own bookkeeping; measured 1.0-1.9 here);
// gRPC pushes the flood back (its streams reset, connections sent GOAWAY or dropped at accept);
// the well-behaved clients are answered throughout, each cycle within 1 s (a retry inside the
// cycle allowed, as a robot's link does, when gRPC's reclaimer picked their connection);
// afterwards a new connection, a session and a synchronous call are served as before.
//
// What it cannot show: a flood from many machines (here one process on loopback, bounded to
// 400 connections and seconds); memory gRPC does not account (protobuf copies of requests, the
// planners' state), which the quota does not bound; that a client's call is never cut: gRPC's
// reclaimers close idle connections and reset streams of whichever connection they pick, not
// only the flood's. Nor a flood of complete big messages as fast as loopback carries them: on
// this 2-core machine that saturates the CPU, and other clients' cycles then miss 1 s with or
// without a quota (measured; the quota still held RSS to 97 MiB, against 580 MiB without).
TEST_F(ConnectionFloodEndToEndTest, HalfSentCallsStayWithinTheQuotaAndOthersAreServed) {
  constexpr int64_t kQuota = 32 * kMiB;
  const int files = RaiseFileLimit(4096);
  const HalfSentCalls::Shape shape{std::min(400, (files - 200) / 2), 4, 1 << 20, 128 << 10};
  testing::ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(Start(&server, "memory_quota_bytes: " + std::to_string(kQuota)));
  std::this_thread::sleep_for(milliseconds(200));
  const int64_t base_rss = RssBytes(pid_);
  int64_t peak_rss = 0;
  const milliseconds deadline(1000 * testing::kSanitizerSlowdown);
  ExpectSteadyClientsServedDuring(server.target(), 4, deadline, [&] {
    PeakSampler sampler(pid_);
    const auto start = Clock::now();
    HalfSentCalls calls(server.port(), shape);
    const int64_t accepted = calls.Open();
    const double opened_s = std::chrono::duration<double>(Clock::now() - start).count();
    std::this_thread::sleep_for(milliseconds(2000));
    calls.Drain();
    std::printf(
        "%d connections x %d half-sent calls: %.1f MiB of %.1f accepted in %.1f s; "
        "pushed back: %d connections dropped at accept, %d streams reset, %d GOAWAYs, "
        "%d connections closed\n",
        shape.connections, shape.streams, InMiB(accepted),
        InMiB(int64_t{shape.connections} * shape.streams * shape.sent_bytes), opened_s,
        calls.refused(), calls.resets(), calls.goaways(), calls.closed());
    EXPECT_GT(calls.refused() + calls.resets() + calls.goaways() + calls.closed(), 0)
        << "the flood never reached the quota, so the RSS bound below shows nothing";
    calls.Close();
    sampler.Stop();
    peak_rss = sampler.peak_rss();
    std::printf("flood over after %.1f s\n",
                std::chrono::duration<double>(Clock::now() - start).count());
  });
  const int64_t bound = base_rss + 2 * kQuota + 32 * kMiB;
  std::printf("server rss: %.1f MiB before, peak %.1f, bound %.1f\n", InMiB(base_rss),
              InMiB(peak_rss), InMiB(bound));
  // ASan's quarantine keeps freed memory (and its shadow adds more): reported, not judged.
  if (!testing::kSanitized) {
    EXPECT_LE(peak_rss, bound);
  }
  ExpectServiceAsBefore(server.target());
  EXPECT_EQ(server.Stop(), 0);
}

// Threads. The flood: 200 connections, each holding a server-reflection stream open (a
// synchronous method: each open one holds a server thread), against max_threads 16; without
// the quota each took a thread (300 streams: 311 threads; DISABLED_MeasureCosts with
// MIRAGE_FLOOD_REFLECTION=1). Meanwhile 4 clients call Plan (callback API: no such thread).
//
// What it shows: gRPC's sync-server threads stay at max_threads, the streams past it are
// refused at once with RESOURCE_EXHAUSTED ("Server Threadpool Exhausted"), Plan is answered
// throughout, and once the streams close the synchronous methods are served again.
// What it cannot show: that the synchronous methods stay available during such a flood: they
// do not (ListPolicies, Hallucinate, ReloadModels share the same threads). Nor what the flood
// does to memory when combined with big messages: held reflection streams and a flood of
// complete 1 MiB requests took RSS past 1 GiB under a 32 MiB quota in a measurement (see
// docs/service.md); this test keeps the two apart.
TEST_F(ConnectionFloodEndToEndTest, SyncMethodThreadsStayWithinMaxThreadsAndPlanIsServed) {
  constexpr int kMaxThreads = 16;
  const int files = RaiseFileLimit(4096);
  const Flood::Shape shape{std::min(200, (files - 200) / 2), 0, 1, 0, 0};
  testing::ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(Start(&server, "max_threads: " + std::to_string(kMaxThreads)));
  std::this_thread::sleep_for(milliseconds(200));
  const int64_t base_threads = ProcStatus(pid_, "Threads");
  int64_t peak_threads = 0;
  int64_t peak_sync = 0;
  const milliseconds deadline(1000 * testing::kSanitizerSlowdown);
  ExpectSteadyClientsServedDuring(server.target(), 4, deadline, [&] {
    PeakSampler sampler(pid_);
    Flood flood(server.target(), shape, 1000);
    flood.Open(seconds(0));
    const auto until = Clock::now() + seconds(10);
    while (flood.ended_reflection() + kMaxThreads < static_cast<size_t>(shape.connections) &&
           Clock::now() < until) {
      std::this_thread::sleep_for(milliseconds(20));
    }
    std::this_thread::sleep_for(milliseconds(1000));
    const int refused = flood.reflection_outcomes().count(grpc::StatusCode::RESOURCE_EXHAUSTED);
    std::printf("%d reflection streams: %d refused (%s)\n", shape.connections, refused,
                flood.reflection_outcomes().Summary().c_str());
    EXPECT_GE(refused, shape.connections - kMaxThreads);
    flood.Close();
    sampler.Stop();
    peak_threads = sampler.peak_threads();
    peak_sync = sampler.peak_sync_threads();
  });
  std::printf("server threads: %ld before, peak %ld, of which gRPC's sync server %ld (bound %d)\n",
              base_threads, peak_threads, peak_sync, kMaxThreads);
  EXPECT_LE(peak_sync, kMaxThreads);
  EXPECT_LT(peak_threads, base_threads + kMaxThreads + 16) << "other threads grew";
  ExpectServiceAsBefore(server.target());
  EXPECT_EQ(server.Stop(), 0);
}

// The defaults leave normal service alone: 1024 PlanStream sessions (max_streams), each on a
// connection of its own as robots hold them, answered and kept open, with gRPC pushing none of
// them back (gRPC counts about 15 KiB of each against the quota: 15 MiB of 128 MiB, below the
// 20% at which it starts to shrink flow-control windows).
TEST_F(ConnectionFloodEndToEndTest, TheDefaultQuotaServes1024SessionsOnConnectionsOfTheirOwn) {
  constexpr int kSessions = 1024;
  if (RaiseFileLimit(4096) < 2 * kSessions + 300) {
    GTEST_SKIP() << "needs an open-file limit of " << 2 * kSessions + 300;
  }
  testing::ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(Start(&server, ""));
  std::this_thread::sleep_for(milliseconds(200));
  const int64_t base_rss = RssBytes(pid_);
  Flood robots(server.target(), {kSessions, 1, 0, 0, 0}, 1000);
  const auto start = Clock::now();
  robots.Open(seconds(30 * testing::kSanitizerSlowdown));
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  std::this_thread::sleep_for(milliseconds(1000));
  std::printf("%d sessions: answered %zu in %.1f s, ended %zu (%s); server rss %.1f -> %.1f MiB\n",
              kSessions, robots.answered_sessions(), took, robots.ended_sessions(),
              robots.session_outcomes().Summary().c_str(), InMiB(base_rss), InMiB(RssBytes(pid_)));
  EXPECT_EQ(robots.answered_sessions(), static_cast<size_t>(kSessions));
  EXPECT_EQ(robots.ended_sessions(), 0u) << robots.session_outcomes().Summary();
  robots.Close();
  EXPECT_EQ(server.Stop(), 0);
}

// What connections, sessions, held streams and big requests cost the server on gRPC 1.51, the
// measurement behind the defaults (docs/service.md has the numbers). Not run by ctest:
//   connection_flood_end_to_end_test --gtest_also_run_disabled_tests --gtest_filter='*Measure*'
// with MIRAGE_FLOOD_LIMITS (the limits block; default: no quota in the way),
// MIRAGE_FLOOD_CONNECTIONS (500), _SESSIONS (4 per connection), _REFLECTION (0), then
// MIRAGE_FLOOD_HALF (half-sent calls per connection, 0: none; _HALF_BYTES sent of each) and
// MIRAGE_FLOOD_BIG (1 MiB Plan calls in flight per connection for _BIG_MS, on
// _BIG_CONNECTIONS other connections). GRPC_TRACE=resource_quota GRPC_VERBOSITY=DEBUG shows
// gRPC's reclamation.
TEST_F(ConnectionFloodEndToEndTest, DISABLED_MeasureCosts) {
  RaiseFileLimit(20000);
  testing::ServerProcess server;
  const std::string limits = std::getenv("MIRAGE_FLOOD_LIMITS") != nullptr
                                 ? std::getenv("MIRAGE_FLOOD_LIMITS")
                                 : "max_streams: 1000000 memory_quota_bytes: 1099511627776 "
                                   "max_threads: 100000";
  ASSERT_NO_FATAL_FAILURE(Start(&server, limits));
  const int connections = EnvInt("MIRAGE_FLOOD_CONNECTIONS", 500);
  const int sessions = EnvInt("MIRAGE_FLOOD_SESSIONS", 4);
  const int reflection = EnvInt("MIRAGE_FLOOD_REFLECTION", 0);
  std::this_thread::sleep_for(milliseconds(300));
  const int64_t base = RssBytes(pid_);
  const int64_t base_threads = ProcStatus(pid_, "Threads");
  std::printf("base: rss %.1f MiB, %ld threads\n", InMiB(base), base_threads);
  {
    Flood idle(server.target(), {connections, 0, 0}, 1000);
    idle.Open(milliseconds(2000));
    const auto until = Clock::now() + seconds(20);
    while (idle.connected() < connections && Clock::now() < until) {
      std::this_thread::sleep_for(milliseconds(50));
    }
    std::this_thread::sleep_for(milliseconds(500));
    const int64_t rss = RssBytes(pid_);
    std::printf("%d idle connections (%d ready): rss %.1f MiB, %.1f KiB each\n", connections,
                idle.connected(), InMiB(rss), InKiB(rss - base) / connections);
  }
  std::this_thread::sleep_for(milliseconds(500));
  const int64_t base2 = RssBytes(pid_);
  std::printf("after closing: rss %.1f MiB\n", InMiB(base2));
  Flood flood(server.target(), {connections, sessions, reflection}, 100000);
  const auto start = Clock::now();
  flood.Open(seconds(60));
  std::this_thread::sleep_for(milliseconds(500));
  const int64_t rss = RssBytes(pid_);
  std::printf(
      "%d connections x (%d sessions + %d reflection) in %.1f s: %zu answered, %zu ended "
      "(%s; reflection %s), rss %.1f MiB (+%.1f over the idle server), %ld threads\n",
      connections, sessions, reflection,
      std::chrono::duration<double>(Clock::now() - start).count(), flood.answered_sessions(),
      flood.ended_sessions(), flood.session_outcomes().Summary().c_str(),
      flood.reflection_outcomes().Summary().c_str(), InMiB(rss), InMiB(rss - base),
      ProcStatus(pid_, "Threads"));
  const int half = EnvInt("MIRAGE_FLOOD_HALF", 0);
  if (half > 0) {
    HalfSentCalls calls(server.port(),
                        {connections, half, 1 << 20, EnvInt("MIRAGE_FLOOD_HALF_BYTES", 128 << 10)});
    const int64_t before = RssBytes(pid_);
    PeakSampler sampler(pid_);
    const auto t0 = Clock::now();
    const int64_t sent = calls.Open();
    const double took = std::chrono::duration<double>(Clock::now() - t0).count();
    std::this_thread::sleep_for(milliseconds(EnvInt("MIRAGE_FLOOD_HALF_MS", 2000)));
    calls.Drain();
    std::printf(
        "half-sent: %d connections x %d calls: %.1f MiB accepted in %.1f s; refused %d, "
        "resets %d, goaways %d, closed %d; rss %.1f -> peak %.1f MiB, now %.1f\n",
        connections, half, InMiB(sent), took, calls.refused(), calls.resets(), calls.goaways(),
        calls.closed(), InMiB(before), InMiB(sampler.peak_rss()), InMiB(RssBytes(pid_)));
  }
  const int big = EnvInt("MIRAGE_FLOOD_BIG", 0);
  if (big > 0) {
    Flood bigs(server.target(),
               {EnvInt("MIRAGE_FLOOD_BIG_CONNECTIONS", connections), 0, 0, big,
                EnvInt("MIRAGE_FLOOD_BIG_BYTES", 1 << 20)},
               200000);
    bigs.Open(seconds(5));
    const int64_t before = RssBytes(pid_);
    PeakSampler sampler(pid_);
    const auto t0 = Clock::now();
    bigs.SendBig(milliseconds(EnvInt("MIRAGE_FLOOD_BIG_MS", 5000)));
    std::printf(
        "big: %d connections x %d calls of 1 MiB for %.1f s: %d sent (%s), rss %.1f -> "
        "peak %.1f MiB, now %.1f\n",
        EnvInt("MIRAGE_FLOOD_BIG_CONNECTIONS", connections), big,
        std::chrono::duration<double>(Clock::now() - t0).count(), bigs.big_started(),
        bigs.big_outcomes().Summary().c_str(), InMiB(before), InMiB(sampler.peak_rss()),
        InMiB(RssBytes(pid_)));
  }
  flood.Close();
}

}  // namespace
}  // namespace mirage
