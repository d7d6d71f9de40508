// The Server class in-process: started on port 0 over an empty models folder (DWA only), one
// Health and one Plan call, /healthz before and during the drain, then Drain and Wait.
#include "server/server.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry/lidar_spec.h"
#include "core/planning/planner.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "proto/convert/plan_request.h"
#include "tests/support/http_get.h"
#include "tests/support/temp_dir.h"

namespace mirage::server {
namespace {

std::string WriteConfig(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/server.textproto";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return "";
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

ServerOptions Options(const testing::ScopedTestDir& dir) {
  ServerOptions options;
  options.config_path = WriteConfig(dir.path(), "metrics { address: \"127.0.0.1:0\" }\n");
  options.address = "127.0.0.1:0";
  options.models_dir = dir.path();  // no *.model files: DWA only
  options.log_level = "warn";
  return options;
}

v1::PlanRequest DwaRequest() {
  planning::Scan scan{geometry::LidarSpec::Ust10lx(30.0), std::vector<float>(720, 3.0f)};
  v1::PlanRequest r;
  r.set_policy("dwa");
  proto_convert::ToLaserScan(scan, r.mutable_scan());
  r.mutable_goal()->mutable_robot_frame()->set_x(4.0);
  r.mutable_velocity()->set_v(0.2);
  return r;
}

TEST(ServerTest, ServesHealthAndPlanThenDrains) {
  testing::ScopedTestDir dir;
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(Options(dir));
  ASSERT_TRUE(server.ok()) << server.status();
  ASSERT_GT((*server)->port(), 0);
  ASSERT_GT((*server)->metrics_port(), 0);

  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                     grpc::InsecureChannelCredentials());
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    grpc::health::v1::HealthCheckResponse answer;
    ASSERT_TRUE(grpc::health::v1::Health::NewStub(channel)
                    ->Check(&context, grpc::health::v1::HealthCheckRequest{}, &answer)
                    .ok());
    EXPECT_EQ(answer.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  }
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::PlanResponse response;
    const grpc::Status status =
        v1::Planner::NewStub(channel)->Plan(&context, DwaRequest(), &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    EXPECT_TRUE(response.has_cmd());
  }
  const int metrics_port = (*server)->metrics_port();
  EXPECT_NE(testing::HttpGet(metrics_port, "/healthz").find(" 200 "), std::string::npos);

  (*server)->Drain(absl::Seconds(1));
  // Drained, not yet waited for: the endpoint still answers, and says unavailable.
  EXPECT_NE(testing::HttpGet(metrics_port, "/healthz").find(" 503 "), std::string::npos);
  (*server)->Wait();
  server->reset();  // the endpoint's socket is closed with it
  EXPECT_EQ(testing::HttpGet(metrics_port, "/healthz"), "");
}

TEST(ServerTest, StartFailuresSayWhatKind) {
  testing::ScopedTestDir dir;
  ServerOptions bad_config = Options(dir);
  bad_config.config_path = WriteConfig(dir.path(), "no_such_field: 1\n");
  EXPECT_EQ(Server::Start(bad_config).status().code(), absl::StatusCode::kInvalidArgument);

  ServerOptions no_models = Options(dir);
  no_models.models_dir = dir.path() + "/absent";
  EXPECT_EQ(Server::Start(no_models).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(ServerTest, DestroyedWithoutDrainShutsDown) {
  testing::ScopedTestDir dir;
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(Options(dir));
  ASSERT_TRUE(server.ok()) << server.status();
  const int metrics_port = (*server)->metrics_port();
  server->reset();
  EXPECT_EQ(testing::HttpGet(metrics_port, "/healthz"), "");
}

}  // namespace
}  // namespace mirage::server
