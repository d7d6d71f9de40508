// End-to-end against a real mirage-server (issue 14's findings of an independent client):
// a Plan whose deadline passes is answered DEADLINE_EXCEEDED, not with a late command; a client's
// long policy or service name is neither echoed whole nor able to wedge the connection; a
// planner_state from another model is refused. The server's own record (its /metrics) tells what it
// did with the expired calls, since the client reports DEADLINE_EXCEEDED whatever the server
// answers.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "client/service/planner_client.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "tests/support/http_get.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

using testing::HttpGet;

// The count of a series in a Prometheus text page, 0 when absent.
double SeriesValue(const std::string& text, const std::string& series) {
  const size_t at = text.find("\n" + series + " ");
  if (at == std::string::npos) return 0.0;
  return std::stod(text.substr(at + series.size() + 2));
}

class BoundedRequestsEndToEndTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    metrics_port_ = server_.StartWithMetrics(
        MIRAGE_SERVER_BINARY, std::string(MIRAGE_SOURCE_DIR) + "/models", dir_.path(), &error);
    ASSERT_GT(metrics_port_, 0) << error;
    // One channel, so every call of a test shares one HTTP/2 connection.
    channel_ = grpc::CreateChannel(server_.target(), grpc::InsecureChannelCredentials());
    stub_ = v1::Planner::NewStub(channel_);
  }

  grpc::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response,
                    std::chrono::microseconds timeout = std::chrono::seconds(5)) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + timeout);
    return stub_->Plan(&context, request, response);
  }

  testing::ScopedTestDir dir_;
  testing::ServerProcess server_;
  int metrics_port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Planner::Stub> stub_;
};

// A request that takes milliseconds to plan: 100000 beams (the most a scan may have) with
// returns 3 m away and a global path of 10000 points (the most a path may have), for dwa (its
// path term measures every rollout against the path).
v1::PlanRequest SlowRequest(const std::string& policy = "dwa") {
  v1::PlanRequest r = testing::OpenPlanRequest(policy);
  constexpr int kBeams = 100000;
  v1::LaserScan* s = r.mutable_scan();
  const float inc = static_cast<float>(2.0 * 2.35619449 / (kBeams - 1));
  s->set_angle_increment(inc);
  s->set_angle_max(s->angle_min() + (kBeams - 1) * inc);
  s->clear_ranges();
  for (int i = 0; i < kBeams; ++i) s->add_ranges(3.0f);
  for (int i = 0; i < 10000; ++i) {  // the longest path a request may carry, 0.4 mm apart
    v1::Point2D* p = r.mutable_global_path()->add_points();
    p->set_x(4.0 * i / 10000.0);
  }
  return r;
}

// docs/service.md: a Plan whose deadline passes before its command is ready gets
// DEADLINE_EXCEEDED, never a late command. A deadline of a quarter of the planning time (at
// least 1 ms, the finest gRPC's C++ client sends; tests/server/raw_deadline_test.sh sends 1 us
// over raw HTTP/2) on a request that takes
// longer to plan: before the fix every call that reached the server was planned and answered
// OK into the void. A fast request (planned well within the millisecond) is not tried here:
// this client puts its deadlines on the wire in whole milliseconds rounded up from its own
// millisecond clock, so even a 100 us deadline reaches the server with 1 to 2 ms left, and an
// answer within them is in time (measured: of 40 Plan and PlanStream calls with 100 us, some
// were planned and answered OK before their deadline).
// The raw probe sends the fast request with "1u" for Plan and PlanStream instead.
TEST_F(BoundedRequestsEndToEndTest, AnExpiredDeadlineIsAnsweredWithoutACommand) {
  v1::PlanResponse response;
  const v1::PlanRequest request = SlowRequest();
  ASSERT_TRUE(Plan(request, &response).ok());  // connected, and the request is valid
  // A quarter of the planning time: long enough for the client to send the request (600 kB;
  // under ASan that takes milliseconds), far shorter than the command takes.
  const auto deadline =
      std::max(std::chrono::microseconds(1000),
               std::chrono::microseconds(static_cast<int64_t>(response.compute_us() / 4.0)));
  const std::string text_before = HttpGet(metrics_port_, "/metrics");
  const std::string ok_series =
      "mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy=\"dwa\",code=\"OK\"}";
  const std::string compute_series = "mirage_planner_compute_seconds_count{policy=\"dwa\"}";
  const double ok_before = SeriesValue(text_before, ok_series);
  const double compute_before = SeriesValue(text_before, compute_series);
  ASSERT_EQ(ok_before, 1.0);
  for (int i = 0; i < 20; ++i) {
    const grpc::Status s = Plan(request, &response, deadline);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  }
  const std::string text = HttpGet(metrics_port_, "/metrics");
  EXPECT_GE(SeriesValue(text,
                        "mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy="
                        "\"dwa\",code=\"DEADLINE_EXCEEDED\"}"),
            1.0)
      << "no call reached the server";
  EXPECT_EQ(SeriesValue(text, ok_series), ok_before) << "a late command was sent as OK";
  // The compute histogram counts commands sent (OK answers) only.
  EXPECT_EQ(SeriesValue(text, compute_series), compute_before);
  EXPECT_TRUE(Plan(request, &response).ok()) << "a call with time to spare is planned";
  std::printf("the largest request (100000 beams, 10000 path points), dwa: planned in %.2f ms\n",
              response.compute_us() * 1e-3);
}

// A 70 kB policy name (over common HTTP/2 header limits if echoed in the status trailer) is
// refused with a short message, and the next call on the same connection is answered.
TEST_F(BoundedRequestsEndToEndTest, LongNamesAreNotEchoedAndTheConnectionStaysUsable) {
  for (size_t length : {200u, 60000u, 70000u, 1000000u}) {
    v1::PlanRequest request = testing::OpenPlanRequest(std::string(length, 'x'));
    v1::PlanResponse response;
    const grpc::Status s = Plan(request, &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << length;
    EXPECT_LT(s.error_message().size(), 200u) << length;
    EXPECT_NE(s.error_message().find(std::to_string(length) + " bytes long"), std::string::npos)
        << s.error_message();
    EXPECT_TRUE(Plan(testing::OpenPlanRequest("hlsd-1.0"), &response).ok()) << "after " << length;
  }
  // An unknown name within the bound is quoted cut short.
  v1::PlanResponse response;
  const grpc::Status unknown = Plan(testing::OpenPlanRequest(std::string(100, 'y')), &response);
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(unknown.error_message().find("'" + std::string(64, 'y') + "'... (+36 bytes)"),
            std::string::npos)
      << unknown.error_message();
  // The health service's name (gRPC's own service) is not echoed either.
  auto health = grpc::health::v1::Health::NewStub(channel_);
  for (size_t length : {70000u, 1000000u}) {
    grpc::health::v1::HealthCheckRequest check;
    check.set_service(std::string(length, 'z'));
    grpc::health::v1::HealthCheckResponse answer;
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    const grpc::Status s = health->Check(&context, check, &answer);
    EXPECT_NE(s.error_code(), grpc::StatusCode::OK) << length;
    EXPECT_NE(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << length;
    EXPECT_LT(s.error_message().size(), 200u) << length;
    EXPECT_TRUE(Plan(testing::OpenPlanRequest("hlsd-1.0"), &response).ok()) << "after " << length;
  }
}

// A planner_state belongs to the model that wrote it: lfh-0.4's is refused by lfh-1.0 and
// accepted back by lfh-0.4; HLSD with and without its safety layer is one model.
TEST_F(BoundedRequestsEndToEndTest, AStateFromAnotherModelIsRefused) {
  v1::PlanResponse first;
  ASSERT_TRUE(Plan(testing::OpenPlanRequest("lfh-0.4"), &first).ok());
  ASSERT_FALSE(first.planner_state().empty());
  v1::PlanRequest foreign = testing::OpenPlanRequest("lfh-1.0");
  foreign.set_planner_state(first.planner_state());
  v1::PlanResponse response;
  const grpc::Status s = Plan(foreign, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("another model"), std::string::npos) << s.error_message();
  v1::PlanRequest own = testing::OpenPlanRequest("lfh-0.4");
  own.set_planner_state(first.planner_state());
  EXPECT_TRUE(Plan(own, &response).ok());

  v1::PlanResponse sober;
  ASSERT_TRUE(Plan(testing::OpenPlanRequest("hlsd-1.0"), &sober).ok());
  v1::PlanRequest guarded = testing::OpenPlanRequest("hlsd-1.0-safety");
  guarded.set_planner_state(sober.planner_state());
  EXPECT_TRUE(Plan(guarded, &response).ok());
  v1::PlanRequest other = testing::OpenPlanRequest("hlsd-0.4");
  other.set_planner_state(sober.planner_state());
  EXPECT_EQ(Plan(other, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace mirage
