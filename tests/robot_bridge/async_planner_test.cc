// The pipelined link's request pool against a real mirage-server, made slow by a real TCP
// proxy: requests overlap instead of queueing, answers come back by id, a full pool refuses,
// and stopping with requests in flight is bounded by their deadlines.
#include "robot_bridge/async_planner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>
#include <thread>

#include "tests/support/open_plan_request.h"
#include "tests/support/server_process.h"
#include "tests/support/tcp_delay_proxy.h"

namespace mirage::robot_bridge {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

class AsyncPlannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string line;
    ASSERT_TRUE(server_.Start(MIRAGE_SERVER_BINARY,
                              {"--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line))
        << line;
  }

  std::unique_ptr<AsyncPlanner> Pool(const std::string& target, int workers) {
    auto make = [target]() {
      PlannerLinkOptions options;
      options.servers = {target};
      return PlannerLink::Create(options);
    };
    absl::StatusOr<std::unique_ptr<AsyncPlanner>> pool = AsyncPlanner::Create(make, workers);
    EXPECT_TRUE(pool.ok()) << pool.status();
    if (!pool.ok()) return nullptr;
    EXPECT_EQ((*pool)->WaitForConnected(Clock::now() + std::chrono::seconds(5)), 1);
    return *std::move(pool);
  }

  // The robot's clock in these tests: steady seconds.
  static double Now() {
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  }

  // Polls until 'count' answers have come (or 10 s).
  static std::vector<RequestPool::Answer> Collect(AsyncPlanner* pool, size_t count) {
    std::vector<RequestPool::Answer> all;
    const Clock::time_point end = Clock::now() + std::chrono::seconds(10);
    while (all.size() < count && Clock::now() < end) {
      const double now = Now();
      for (RequestPool::Answer& a : pool->Poll(now)) {
        EXPECT_LE(a.arrived_at, now);
        all.push_back(std::move(a));
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    return all;
  }

  testing::ServerProcess server_;
};

TEST_F(AsyncPlannerTest, RequestsOverlapOnASlowLinkAndComeBackById) {
  // 100 ms each way: a round trip of at least 200 ms. Four at once take about one round trip,
  // not four.
  testing::TcpDelayProxy slow(server_.port(), milliseconds(100));
  ASSERT_TRUE(slow.Start());
  std::unique_ptr<AsyncPlanner> pool = Pool("127.0.0.1:" + std::to_string(slow.port()), 4);
  ASSERT_NE(pool, nullptr);
  const Clock::time_point start = Clock::now();
  const double sent = Now();
  for (uint64_t id = 1; id <= 4; ++id) {
    ASSERT_TRUE(pool->Submit(id, testing::OpenPlanRequest("hlsd-1.0"), sent, 5.0));
  }
  EXPECT_EQ(pool->in_flight(), 4);
  EXPECT_FALSE(pool->Submit(5, testing::OpenPlanRequest("hlsd-1.0"), sent, 5.0))
      << "every worker is busy";
  const std::vector<RequestPool::Answer> done = Collect(pool.get(), 4);
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  ASSERT_EQ(done.size(), 4u);
  std::set<uint64_t> ids;
  for (const RequestPool::Answer& a : done) {
    EXPECT_TRUE(a.response.ok()) << a.response.status();
    EXPECT_FALSE(a.server.empty());
    // When it came, on the robot's clock - not when the 20 ms poll noticed it.
    EXPECT_GE(a.arrived_at - sent, 0.19);
    EXPECT_LT(a.arrived_at - sent, 0.19 + 0.1);
    ids.insert(a.id);
  }
  EXPECT_EQ(ids, (std::set<uint64_t>{1, 2, 3, 4}));
  EXPECT_LT(took, 0.2 * 4) << "the requests were answered one after another";
  EXPECT_EQ(pool->in_flight(), 0);
  EXPECT_TRUE(pool->Submit(6, testing::OpenPlanRequest("hlsd-1.0"), Now(), 5.0));
  EXPECT_EQ(Collect(pool.get(), 1).size(), 1u);
}

TEST_F(AsyncPlannerTest, ErrorsAndDeadlinesAreCompletionsToo) {
  testing::TcpDelayProxy slow(server_.port(), milliseconds(150));
  ASSERT_TRUE(slow.Start());
  std::unique_ptr<AsyncPlanner> pool = Pool("127.0.0.1:" + std::to_string(slow.port()), 2);
  ASSERT_NE(pool, nullptr);
  ASSERT_TRUE(pool->Submit(1, testing::OpenPlanRequest("no-such-policy"), Now(), 5.0));
  ASSERT_TRUE(pool->Submit(2, testing::OpenPlanRequest("hlsd-1.0"), Now(), 0.05));
  std::vector<RequestPool::Answer> done = Collect(pool.get(), 2);
  ASSERT_EQ(done.size(), 2u);
  for (const RequestPool::Answer& c : done) {
    const absl::StatusCode expected =
        c.id == 1 ? absl::StatusCode::kNotFound : absl::StatusCode::kDeadlineExceeded;
    EXPECT_EQ(c.response.status().code(), expected) << c.id << ": " << c.response.status();
  }
}

TEST_F(AsyncPlannerTest, StoppingWithRequestsInFlightIsBoundedByTheirDeadlines) {
  testing::TcpDelayProxy slow(server_.port(), milliseconds(2000));
  ASSERT_TRUE(slow.Start());
  std::unique_ptr<AsyncPlanner> pool = Pool("127.0.0.1:" + std::to_string(slow.port()), 2);
  ASSERT_NE(pool, nullptr);
  ASSERT_TRUE(pool->Submit(1, testing::OpenPlanRequest("hlsd-1.0"), Now(), 0.3));
  std::this_thread::sleep_for(milliseconds(100));  // a worker has taken it and is waiting
  const Clock::time_point start = Clock::now();
  pool.reset();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 2.0);
}

TEST(AsyncPlannerCreateTest, WorkerCountsOutsideOneTo64AreRefused) {
  auto make = []() {
    PlannerLinkOptions options;
    options.servers = {"127.0.0.1:1"};
    return PlannerLink::Create(options);
  };
  EXPECT_EQ(AsyncPlanner::Create(make, 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(AsyncPlanner::Create(make, 65).status().code(), absl::StatusCode::kInvalidArgument);
  auto fails = []() -> absl::StatusOr<std::unique_ptr<PlannerLink>> {
    return absl::InvalidArgumentError("no servers");
  };
  EXPECT_EQ(AsyncPlanner::Create(fails, 2).status().message(), "no servers");
}

}  // namespace
}  // namespace mirage::robot_bridge
