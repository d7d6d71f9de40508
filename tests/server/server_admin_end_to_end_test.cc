// End-to-end: model reload (SIGHUP and mirage.v1.Admin/ReloadModels), health while loading,
// deadlines and cancellation, on a real mirage-server process with a models directory of its
// own.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "grpc/health/v1/health.grpc.pb.h"
#include "mirage/v1/admin_service.grpc.pb.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

namespace fs = std::filesystem;
using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

std::chrono::system_clock::time_point In(double seconds) {
  return std::chrono::system_clock::now() +
         std::chrono::microseconds(static_cast<int64_t>(seconds * 1e6));
}

class ServerAdminTest : public ::testing::Test {
 protected:
  void SetUp() override {
    models_ = dir_.path() + "/models";
    fs::create_directories(models_);
    const std::string shipped = std::string(MIRAGE_SOURCE_DIR) + "/models/";
    fs::copy_file(shipped + "hlsd-1.0.model", models_ + "/hlsd-1.0.model");
    fs::copy_file(shipped + "lfh-1.0.model", models_ + "/lfh-1.0.model");
    std::string line;
    ASSERT_TRUE(server_.Start(MIRAGE_SERVER_BINARY, {"--models", models_}, &line)) << line;
    channel_ = grpc::CreateChannel(server_.target(), grpc::InsecureChannelCredentials());
    planner_ = v1::Planner::NewStub(channel_);
    admin_ = v1::Admin::NewStub(channel_);
    health_ = grpc::health::v1::Health::NewStub(channel_);
  }

  std::vector<std::string> Policies() {
    grpc::ClientContext context;
    context.set_deadline(In(5));
    v1::ListPoliciesResponse response;
    EXPECT_TRUE(planner_->ListPolicies(&context, {}, &response).ok());
    std::vector<std::string> names;
    for (const v1::Policy& p : response.policies()) names.push_back(p.name());
    return names;
  }

  HealthCheckResponse::ServingStatus Health(const std::string& service) {
    grpc::ClientContext context;
    context.set_deadline(In(5));
    HealthCheckRequest request;
    request.set_service(service);
    HealthCheckResponse response;
    const grpc::Status s = health_->Check(&context, request, &response);
    return s.ok() ? response.status() : HealthCheckResponse::UNKNOWN;
  }

  grpc::Status Reload(v1::ReloadModelsResponse* response) {
    grpc::ClientContext context;
    context.set_deadline(In(30));
    return admin_->ReloadModels(&context, {}, response);
  }

  // An open-field 720-beam request for 'policy'.
  static v1::PlanRequest Request(const std::string& policy) {
    return testing::OpenPlanRequest(policy);
  }

  grpc::Status Plan(const std::string& policy, v1::PlanResponse* response) {
    grpc::ClientContext context;
    context.set_deadline(In(5));
    return planner_->Plan(&context, Request(policy), response);
  }

  testing::ScopedTestDir dir_;
  std::string models_;
  testing::ServerProcess server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Planner::Stub> planner_;
  std::unique_ptr<v1::Admin::Stub> admin_;
  std::unique_ptr<grpc::health::v1::Health::Stub> health_;
};

TEST_F(ServerAdminTest, ReloadRpcServesAddedAndDropsRemovedModels) {
  EXPECT_EQ(Policies(),
            (std::vector<std::string>{"dwa", "hlsd-1.0", "hlsd-1.0-safety", "lfh-1.0"}));
  fs::remove(models_ + "/lfh-1.0.model");
  fs::copy_file(std::string(MIRAGE_SOURCE_DIR) + "/models/hlsd-0.4.model",
                models_ + "/hlsd-0.4.model");
  v1::ReloadModelsResponse response;
  const grpc::Status s = Reload(&response);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(response.generation(), 2u);
  EXPECT_EQ(response.policies_size(), 5);
  EXPECT_GT(response.load_seconds(), 0.0);
  EXPECT_EQ(Policies(), (std::vector<std::string>{"dwa", "hlsd-0.4", "hlsd-0.4-safety", "hlsd-1.0",
                                                  "hlsd-1.0-safety"}));
  v1::PlanResponse plan;
  EXPECT_TRUE(Plan("hlsd-0.4", &plan).ok());
  EXPECT_EQ(Plan("lfh-1.0", &plan).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Health(""), HealthCheckResponse::SERVING);
  EXPECT_EQ(Health("hlsd-0.4"), HealthCheckResponse::SERVING);
  EXPECT_EQ(Health("lfh-1.0"), HealthCheckResponse::NOT_SERVING);
}

TEST_F(ServerAdminTest, FailedReloadKeepsTheOldModelsServing) {
  {
    std::ofstream bad(models_ + "/broken.model", std::ios::binary);
    bad << "not a model file at all";
  }
  fs::remove(models_ + "/lfh-1.0.model");  // would go away if the reload succeeded
  v1::ReloadModelsResponse response;
  const grpc::Status s = Reload(&response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("broken.model"), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("previous models keep serving"), std::string::npos);
  EXPECT_EQ(Policies(),
            (std::vector<std::string>{"dwa", "hlsd-1.0", "hlsd-1.0-safety", "lfh-1.0"}));
  v1::PlanResponse plan;
  EXPECT_TRUE(Plan("lfh-1.0", &plan).ok());
  EXPECT_EQ(Health(""), HealthCheckResponse::SERVING);
  EXPECT_EQ(Health("lfh-1.0"), HealthCheckResponse::SERVING);
}

TEST_F(ServerAdminTest, HealthIsNotServingWhileLoadingAndPlansKeepBeingAnswered) {
  std::atomic<bool> done{false};
  std::thread reload([&] {
    v1::ReloadModelsResponse response;
    EXPECT_TRUE(Reload(&response).ok());
    done = true;
  });
  bool saw_not_serving = false;
  int plans_ok = 0, plans_failed = 0;
  while (!done) {
    if (Health("mirage.v1.Planner") == HealthCheckResponse::NOT_SERVING) saw_not_serving = true;
    v1::PlanResponse plan;
    (Plan("hlsd-1.0", &plan).ok() ? plans_ok : plans_failed)++;
  }
  reload.join();
  EXPECT_TRUE(saw_not_serving);
  EXPECT_GT(plans_ok, 0);
  EXPECT_EQ(plans_failed, 0);  // the old models answered throughout
  EXPECT_EQ(Health("mirage.v1.Planner"), HealthCheckResponse::SERVING);
}

TEST_F(ServerAdminTest, SighupReloads) {
  fs::remove(models_ + "/lfh-1.0.model");
  server_.Signal(SIGHUP);
  std::vector<std::string> names;
  for (int i = 0; i < 100; ++i) {
    names = Policies();
    if (names.size() == 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"dwa", "hlsd-1.0", "hlsd-1.0-safety"}));
  EXPECT_EQ(server_.Stop(), 0);
}

TEST_F(ServerAdminTest, ExpiredDeadlineIsDeadlineExceededAndTheServerCarriesOn) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() - std::chrono::seconds(1));
  v1::PlanResponse response;
  EXPECT_EQ(planner_->Plan(&context, Request("hlsd-1.0"), &response).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_TRUE(Plan("hlsd-1.0", &response).ok());
}

TEST_F(ServerAdminTest, CancelledStreamsEndAndTheServerCarriesOn) {
  for (int k = 0; k < 20; ++k) {
    grpc::ClientContext context;
    auto stream = planner_->PlanStream(&context);
    v1::PlanResponse response;
    ASSERT_TRUE(stream->Write(Request("lfh-1.0")));
    ASSERT_TRUE(stream->Read(&response));
    stream->Write(Request("lfh-1.0"));  // in flight when cancelled
    context.TryCancel();
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  v1::PlanResponse response;
  EXPECT_TRUE(Plan("lfh-1.0", &response).ok());
  EXPECT_EQ(server_.Stop(), 0);  // no call left hanging: the drain finishes
}

TEST_F(ServerAdminTest, ShutdownEndsStreamsAtACycleBoundaryAndExitsPromptly) {
  grpc::ClientContext context;
  context.set_deadline(In(20));
  auto stream = planner_->PlanStream(&context);
  v1::PlanResponse response;
  ASSERT_TRUE(stream->Write(Request("hlsd-1.0")));
  ASSERT_TRUE(stream->Read(&response));
  const auto t0 = std::chrono::steady_clock::now();
  server_.Signal(SIGTERM);
  // Health goes NOT_SERVING at once (or the server is already gone).
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NE(Health(""), HealthCheckResponse::SERVING);
  // The stream ends with UNAVAILABLE at a cycle boundary, so the robot can move to another
  // replica: after answering the next message, or at once when the server finished writing the
  // last answer only after the drain began (the client may read an answer before the server
  // sees its write complete).
  int answered = 0;
  if (stream->Write(Request("hlsd-1.0"))) {
    while (stream->Read(&response)) ++answered;
  }
  EXPECT_LE(answered, 1);
  const grpc::Status s = stream->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << s.error_message();
  EXPECT_EQ(server_.Stop(), 0);
  // Well within the 5 s drain: nothing was left in flight.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST_F(ServerAdminTest, IdleConnectionsDoNotHoldUpShutdown) {
  v1::PlanResponse response;
  ASSERT_TRUE(Plan("hlsd-1.0", &response).ok());  // the channel stays open
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(server_.Stop(), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

}  // namespace
}  // namespace mirage
