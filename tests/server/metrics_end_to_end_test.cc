// End-to-end: a real mirage-server process with metrics on, scraped over HTTP like Prometheus
// does, after real calls through the client library.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <string>

#include "client/service/planner_client.h"
#include "mirage/v1/admin_service.grpc.pb.h"
#include "tests/support/http_get.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

using testing::HttpGet;

class MetricsEndToEndTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    metrics_port_ = server_.StartWithMetrics(
        MIRAGE_SERVER_BINARY, std::string(MIRAGE_SOURCE_DIR) + "/models", dir_.path(), &error);
    ASSERT_GT(metrics_port_, 0) << error;
    client_ = std::make_unique<client::PlannerClient>(server_.target());
  }

  static v1::PlanRequest Request(const std::string& policy) {
    return testing::OpenPlanRequest(policy);
  }

  testing::ScopedTestDir dir_;
  testing::ServerProcess server_;
  int metrics_port_ = 0;
  std::unique_ptr<client::PlannerClient> client_;
};

TEST_F(MetricsEndToEndTest, CountsRequestsByPolicyAndCodeAndReportsModels) {
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(client_->Plan(Request("hlsd-1.0"), 5.0).ok());
  EXPECT_EQ(client_->Plan(Request("no-such-policy"), 5.0).status().code(),
            absl::StatusCode::kNotFound);
  v1::PlanRequest bad = Request("lfh-1.0");
  bad.mutable_scan()->set_ranges(7, -1.0f);
  EXPECT_EQ(client_->Plan(bad, 5.0).status().code(), absl::StatusCode::kInvalidArgument);

  const std::string text = HttpGet(metrics_port_, "/metrics");
  ASSERT_EQ(text.rfind("HTTP/1.1 200", 0), 0u) << text.substr(0, 200);
  EXPECT_NE(text.find("text/plain; version=0.0.4"), std::string::npos);
  for (const char* line : {
           "mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy=\"hlsd-1.0\","
           "code=\"OK\"} 3\n",
           "mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy=\"_unknown\","
           "code=\"NOT_FOUND\"} 1\n",
           "mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy=\"lfh-1.0\","
           "code=\"INVALID_ARGUMENT\"} 1\n",
           "mirage_request_duration_seconds_count{method=\"/mirage.v1.Planner/Plan\","
           "policy=\"hlsd-1.0\"} 3\n",
           "mirage_planner_compute_seconds_count{policy=\"hlsd-1.0\"} 3\n",
           "mirage_model_info{policy=\"dwa\",kind=\"dwa\",version=\"builtin\"} 1\n",
           "mirage_build_info{version=\"",
       }) {
    EXPECT_NE(text.find(line), std::string::npos) << "missing: " << line;
  }
  EXPECT_NE(text.find("mirage_model_info{policy=\"lfh-1.0\",kind=\"lfh\",version=\"lfh-1.0 "),
            std::string::npos);
  EXPECT_EQ(text.find("no-such-policy"), std::string::npos);  // no series from client input
  EXPECT_EQ(HttpGet(metrics_port_, "/healthz").rfind("HTTP/1.1 200", 0), 0u);
}

TEST_F(MetricsEndToEndTest, CountsReloads) {
  auto admin =
      v1::Admin::NewStub(grpc::CreateChannel(server_.target(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  v1::ReloadModelsResponse response;
  ASSERT_TRUE(admin->ReloadModels(&context, {}, &response).ok());
  const std::string text = HttpGet(metrics_port_, "/metrics");
  EXPECT_NE(text.find("mirage_reloads_total{result=\"success\"} 1\n"), std::string::npos);
  EXPECT_NE(text.find("mirage_reloads_total{result=\"failure\"} 0\n"), std::string::npos);
}

}  // namespace
}  // namespace mirage
