// End-to-end against a real mirage-server: PlanRequest.lookahead (docs/remote_planning.md) -
// the answer is planned for the predicted pose and carries a command horizon, on Plan and
// PlanStream; bad lookaheads are INVALID_ARGUMENT naming the field.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "mirage/v1/planner_service.grpc.pb.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/server_process.h"

namespace mirage {
namespace {

class LookaheadEndToEndTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string line;
    ASSERT_TRUE(server_.Start(MIRAGE_SERVER_BINARY,
                              {"--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line))
        << line;
    stub_ = v1::Planner::NewStub(
        grpc::CreateChannel(server_.target(), grpc::InsecureChannelCredentials()));
  }

  grpc::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    return stub_->Plan(&context, request, response);
  }

  // An open request with the robot at 'v' m/s and 'in_flight' = (cmd, duration) pairs.
  static v1::PlanRequest Ahead(const std::string& policy, double v, double w, double duration,
                               int steps) {
    v1::PlanRequest r = testing::OpenPlanRequest(policy);
    r.mutable_velocity()->set_v(v);
    r.mutable_velocity()->set_w(w);
    v1::TimedCommand* c = r.mutable_lookahead()->add_in_flight();
    c->mutable_cmd()->set_v(v);
    c->mutable_cmd()->set_w(w);
    c->set_duration_s(duration);
    r.mutable_lookahead()->set_horizon_steps(static_cast<uint32_t>(steps));
    r.mutable_lookahead()->set_horizon_period_s(0.05);
    return r;
  }

  testing::ServerProcess server_;
  std::unique_ptr<v1::Planner::Stub> stub_;
};

TEST_F(LookaheadEndToEndTest, EveryPolicyAnswersAHorizonFromThePredictedPose) {
  for (const char* policy : {"lfh-1.0", "lfh-0.4", "hlsd-1.0", "hlsd-0.4", "dwa"}) {
    v1::PlanResponse response;
    const grpc::Status st = Plan(Ahead(policy, 0.5, 0.0, 0.2, 8), &response);
    ASSERT_TRUE(st.ok()) << policy << ": " << st.error_message();
    EXPECT_NEAR(response.predicted_pose().x(), 0.1, 1e-9) << policy;  // 0.2 s at 0.5 m/s
    EXPECT_NEAR(response.predicted_pose().y(), 0.0, 1e-9) << policy;
    ASSERT_EQ(response.horizon_size(), 8) << policy;
    EXPECT_EQ(response.horizon(0).v(), response.cmd().v()) << policy;
    EXPECT_EQ(response.horizon(0).w(), response.cmd().w()) << policy;
    for (const v1::Twist2D& t : response.horizon()) {
      EXPECT_TRUE(std::isfinite(t.v()) && std::isfinite(t.w())) << policy;
      EXPECT_LE(std::abs(t.v()), 2.0) << policy;
    }
    EXPECT_GT(response.compute_us(), 0.0) << policy;
  }
}

TEST_F(LookaheadEndToEndTest, WithoutALookaheadThereIsNoHorizon) {
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(testing::OpenPlanRequest("hlsd-1.0"), &response).ok());
  EXPECT_EQ(response.horizon_size(), 0);
  EXPECT_FALSE(response.has_predicted_pose());
}

// The goal is straight ahead at the scan, but the robot will have turned left (and come to
// rest) by the time the command applies: planned for then, the command turns back right.
TEST_F(LookaheadEndToEndTest, TheCommandIsForThePoseWhenItApplies) {
  for (const char* policy : {"lfh-1.0", "hlsd-1.0", "dwa"}) {
    v1::PlanResponse now, later;
    ASSERT_TRUE(Plan(testing::OpenPlanRequest(policy), &now).ok()) << policy;
    v1::PlanRequest turned = Ahead(policy, 0.2, 1.2, 0.6, 1);
    v1::TimedCommand* rest = turned.mutable_lookahead()->add_in_flight();
    rest->mutable_cmd();  // zero
    rest->set_duration_s(0.4);
    ASSERT_TRUE(Plan(turned, &later).ok()) << policy;
    EXPECT_GT(later.predicted_pose().yaw(), 0.4) << policy;
    EXPECT_LT(later.cmd().w(), now.cmd().w() - 0.1)
        << policy << ": " << now.cmd().w() << " then " << later.cmd().w();
  }
}

TEST_F(LookaheadEndToEndTest, BadLookaheadsAreInvalidArgumentNamingTheField) {
  struct Case {
    v1::PlanRequest request;
    const char* says;
  };
  v1::PlanRequest steps = Ahead("hlsd-1.0", 0.5, 0.0, 0.1, 21);
  v1::PlanRequest nan = Ahead("hlsd-1.0", 0.5, 0.0, 0.1, 5);
  nan.mutable_lookahead()->mutable_in_flight(0)->mutable_cmd()->set_v(std::nan(""));
  v1::PlanRequest many = Ahead("hlsd-1.0", 0.5, 0.0, 0.01, 5);
  for (int i = 0; i < 64; ++i)
    *many.mutable_lookahead()->add_in_flight() = many.lookahead().in_flight(0);
  v1::PlanRequest period = Ahead("hlsd-1.0", 0.5, 0.0, 0.1, 5);
  period.mutable_lookahead()->set_horizon_period_s(5.0);
  v1::PlanRequest total = Ahead("dwa", 0.5, 0.0, 1.5, 5);
  *total.mutable_lookahead()->add_in_flight() = total.lookahead().in_flight(0);
  for (const Case& c :
       {Case{steps, "lookahead.horizon_steps"}, Case{nan, "lookahead.in_flight[0].cmd"},
        Case{many, "lookahead.in_flight has 65"}, Case{period, "lookahead.horizon_period_s"},
        Case{total, "lookahead.in_flight lasts"}}) {
    v1::PlanResponse response;
    const grpc::Status st = Plan(c.request, &response);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.says;
    EXPECT_NE(st.error_message().find(c.says), std::string::npos) << st.error_message();
  }
}

TEST_F(LookaheadEndToEndTest, PlanStreamAnswersHorizonsToo) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  auto stream = stub_->PlanStream(&context);
  for (int k = 0; k < 3; ++k) {
    v1::PlanRequest request = Ahead("lfh-1.0", 0.4, 0.0, 0.1, 4);
    ASSERT_TRUE(stream->Write(request));
    v1::PlanResponse response;
    ASSERT_TRUE(stream->Read(&response));
    EXPECT_EQ(response.horizon_size(), 4);
    EXPECT_NEAR(response.predicted_pose().x(), 0.04, 1e-9);
  }
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

}  // namespace
}  // namespace mirage
