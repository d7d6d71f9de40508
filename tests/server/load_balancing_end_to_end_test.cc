// End-to-end: one client target that resolves to two real mirage-server processes (gRPC's
// "ipv4:A,B" target, which goes through the same resolver-to-load-balancer path as a DNS name
// with two A records, e.g. a Kubernetes headless Service). Each server's /metrics says how many
// calls it answered.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "absl/strings/numbers.h"
#include "client/service/channel.h"
#include "client/service/planner_client.h"
#include "tests/support/http_get.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

constexpr int kCalls = 40;

class LoadBalancingEndToEndTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string config = dir_.path() + "/server.textproto";
    std::ofstream(config) << "metrics { address: \"127.0.0.1:0\" }\n";
    for (int i = 0; i < 2; ++i) {
      std::string line;
      ASSERT_TRUE(servers_[i].Start(
          MIRAGE_SERVER_BINARY,
          {"--config", config, "--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line))
          << line;
      const std::string metrics_line = servers_[i].ReadLine();
      ASSERT_NE(metrics_line.find("metrics on http://127.0.0.1:"), std::string::npos);
      metrics_ports_[i] = std::stoi(metrics_line.substr(metrics_line.rfind(':') + 1));
    }
    both_ = "ipv4:127.0.0.1:" + std::to_string(servers_[0].port()) +
            ",127.0.0.1:" + std::to_string(servers_[1].port());
  }

  static v1::PlanRequest Request() { return testing::OpenPlanRequest("hlsd-1.0"); }

  // How many Plan calls server 'i' answered with OK, from its /metrics.
  int Answered(int i) const {
    const std::string text = testing::HttpGet(metrics_ports_[i], "/metrics");
    const std::string series =
        "mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy=\"hlsd-1.0\","
        "code=\"OK\"} ";
    const size_t at = text.find(series);
    if (at == std::string::npos) return 0;  // no call yet: no series
    const size_t begin = at + series.size();
    int count = -1;
    EXPECT_TRUE(absl::SimpleAtoi(text.substr(begin, text.find('\n', begin) - begin), &count));
    return count;
  }

  // kCalls sequential Plans through one channel to 'options'; how many succeeded.
  static int Call(const client::ChannelOptions& options, int calls = kCalls) {
    absl::StatusOr<client::PlannerClient> client = client::PlannerClient::Connect(options);
    EXPECT_TRUE(client.ok()) << client.status();
    if (!client.ok()) return 0;
    int ok = 0;
    for (int i = 0; i < calls; ++i) {
      absl::StatusOr<v1::PlanResponse> r = client->Plan(Request(), 5.0);
      if (r.ok()) {
        ++ok;
      } else {
        ADD_FAILURE() << "call " << i << ": " << r.status();
      }
    }
    return ok;
  }

  testing::ScopedTestDir dir_;
  testing::ServerProcess servers_[2];
  int metrics_ports_[2] = {0, 0};
  std::string both_;
};

TEST_F(LoadBalancingEndToEndTest, RoundRobinSpreadsCallsOverEveryAddress) {
  client::ChannelOptions options;
  options.target = both_;
  ASSERT_EQ(options.load_balancing, "round_robin");  // the default
  absl::StatusOr<client::PlannerClient> client = client::PlannerClient::Connect(options);
  ASSERT_TRUE(client.ok()) << client.status();
  // Round robin picks among the connections that are ready; until the second one is, every
  // call goes to the first (on a loaded 2-core machine that can be dozens of calls). So call
  // until both servers have answered, then count.
  int warm_up = 0;
  while (Answered(0) == 0 || Answered(1) == 0) {
    ASSERT_LT(warm_up++, 2000) << "the second address never became ready";
    ASSERT_TRUE(client->Plan(Request(), 5.0).ok());
  }
  const int a0 = Answered(0);
  const int b0 = Answered(1);
  for (int i = 0; i < kCalls; ++i) ASSERT_TRUE(client->Plan(Request(), 5.0).ok()) << i;
  const int a = Answered(0) - a0;
  const int b = Answered(1) - b0;
  EXPECT_EQ(a + b, kCalls);
  // With both ready, the picks alternate: each address gets half.
  EXPECT_EQ(a, kCalls / 2) << a << " / " << b;
  EXPECT_EQ(b, kCalls / 2) << a << " / " << b;
}

TEST_F(LoadBalancingEndToEndTest, PickFirstSendsEveryCallToOneAddress) {
  client::ChannelOptions options;
  options.target = both_;
  options.load_balancing = "pick_first";
  ASSERT_EQ(Call(options), kCalls);
  const int a = Answered(0);
  const int b = Answered(1);
  EXPECT_EQ(a + b, kCalls);
  EXPECT_TRUE((a == kCalls && b == 0) || (a == 0 && b == kCalls)) << a << " / " << b;
}

TEST_F(LoadBalancingEndToEndTest, RoundRobinGoesOnWithTheOtherAddressWhenOneStops) {
  client::ChannelOptions options;
  options.target = both_;
  absl::StatusOr<client::PlannerClient> client = client::PlannerClient::Connect(options);
  ASSERT_TRUE(client.ok());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(client->Plan(Request(), 5.0).ok());
  const int before = Answered(1);
  ASSERT_EQ(servers_[0].Stop(), 0);  // a graceful drain: GOAWAY, then the process exits
  // A call picked for the stopping server just as its connection closes can fail once with
  // UNAVAILABLE (seen under ASan's slowdown); the bridge retries such a call on the next
  // replica. Every call after that goes to the other server.
  int failed = 0;
  for (int i = 0; i < kCalls; ++i) {
    absl::StatusOr<v1::PlanResponse> r = client->Plan(Request(), 5.0);
    if (!r.ok()) {
      ++failed;
      EXPECT_EQ(r.status().code(), absl::StatusCode::kUnavailable) << r.status();
      EXPECT_LE(i, 1) << "call " << i << " after the stop: " << r.status();
    }
  }
  EXPECT_LE(failed, 1);
  EXPECT_EQ(Answered(1), before + kCalls - failed);
}

TEST(LoadBalancingOptionsTest, UnknownPolicyIsRefused) {
  client::ChannelOptions options;
  options.load_balancing = "least_request";
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::MakeChannel(options);
  ASSERT_EQ(channel.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(channel.status().message().find("least_request"), std::string::npos);
  EXPECT_TRUE(client::IsLoadBalancingPolicy("round_robin"));
  EXPECT_TRUE(client::IsLoadBalancingPolicy("pick_first"));
  EXPECT_FALSE(client::IsLoadBalancingPolicy(""));
}

}  // namespace
}  // namespace mirage
