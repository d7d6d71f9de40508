#include "server/metrics/metrics_interceptor.h"

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "mirage/v1/planner_service.grpc.pb.h"

namespace mirage::server::metrics {
namespace {

// Policies: "fast" answers at once (compute_us 123), "slow" after 300 ms, anything else is
// NOT_FOUND. Hallucinate is left UNIMPLEMENTED.
class FakePlanner final : public v1::Planner::Service {
 public:
  grpc::Status Plan(grpc::ServerContext*, const v1::PlanRequest* request,
                    v1::PlanResponse* response) override {
    if (request->policy() == "slow") std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (request->policy() != "fast" && request->policy() != "slow") {
      return grpc::Status(grpc::StatusCode::NOT_FOUND, "unknown policy");
    }
    response->set_compute_us(123.0);
    return grpc::Status::OK;
  }
  grpc::Status PlanStream(
      grpc::ServerContext*,
      grpc::ServerReaderWriter<v1::PlanResponse, v1::PlanRequest>* stream) override {
    v1::PlanRequest request;
    while (stream->Read(&request)) {
      if (request.policy() != "fast") return grpc::Status(grpc::StatusCode::NOT_FOUND, "unknown");
      v1::PlanResponse response;
      response.set_compute_us(50.0);
      if (!stream->Write(response)) break;
    }
    return grpc::Status::OK;
  }
  grpc::Status ListPolicies(grpc::ServerContext*, const v1::ListPoliciesRequest*,
                            v1::ListPoliciesResponse*) override {
    return grpc::Status::OK;
  }
};

// The value of one series in 'text' (e.g. 'mirage_streams_active'), or -1 when it is absent.
double Sample(const std::string& text, const std::string& series) {
  const std::string key = absl::StrCat("\n", series, " ");
  const size_t at = text.find(key);
  if (at == std::string::npos) return -1.0;
  const size_t begin = at + key.size();
  double value = 0.0;
  if (!absl::SimpleAtod(text.substr(begin, text.find('\n', begin) - begin), &value)) return -2.0;
  return value;
}

std::string Requests(absl::string_view method, absl::string_view policy, absl::string_view code) {
  return absl::StrCat("mirage_requests_total{method=\"", method, "\",policy=\"", policy,
                      "\",code=\"", code, "\"}");
}

constexpr char kPlan[] = "/mirage.v1.Planner/Plan";
constexpr char kPlanStream[] = "/mirage.v1.Planner/PlanStream";

class MetricsInterceptorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    metrics_.SetModels({{"fast", "fake", "1"}, {"slow", "fake", "1"}});
    grpc::EnableDefaultHealthCheckService(true);
    grpc::ServerBuilder builder;
    int port = 0;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.SetMaxReceiveMessageSize(4096);
    builder.RegisterService(&service_);
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
    creators.push_back(MakeMetricsInterceptorFactory(&metrics_));
    builder.experimental().SetInterceptorCreators(std::move(creators));
    server_ = builder.BuildAndStart();
    ASSERT_NE(server_, nullptr);
    ASSERT_GT(port, 0);
    channel_ =
        grpc::CreateChannel(absl::StrCat("127.0.0.1:", port), grpc::InsecureChannelCredentials());
    stub_ = v1::Planner::NewStub(channel_);
  }
  void TearDown() override { server_->Shutdown(); }

  grpc::Status Plan(const std::string& policy, int deadline_ms = 5000) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(deadline_ms));
    v1::PlanRequest request;
    request.set_policy(policy);
    v1::PlanResponse response;
    return stub_->Plan(&context, request, &response);
  }
  // The server records a call as its status goes out, which may be just after the client has
  // it: wait until 'series' reaches 'value' (or give up after 2 s).
  double WaitFor(const std::string& series, double value) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    double v = Sample(registry_.Render(), series);
    while (v != value && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      v = Sample(registry_.Render(), series);
    }
    return v;
  }

  MetricsRegistry registry_;
  ServerMetrics metrics_{&registry_, "test"};
  FakePlanner service_;
  std::unique_ptr<grpc::Server> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Planner::Stub> stub_;
};

TEST_F(MetricsInterceptorTest, UnaryCallsByPolicyAndCode) {
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(Plan("fast").ok());
  EXPECT_EQ(Plan("missing").error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Plan("").error_code(), grpc::StatusCode::NOT_FOUND);
  grpc::ClientContext context;
  v1::ListPoliciesResponse listing;
  ASSERT_TRUE(stub_->ListPolicies(&context, v1::ListPoliciesRequest(), &listing).ok());

  EXPECT_EQ(WaitFor(Requests(kPlan, "fast", "OK"), 3), 3);
  EXPECT_EQ(WaitFor(Requests(kPlan, "_unknown", "NOT_FOUND"), 1), 1);
  EXPECT_EQ(WaitFor(Requests(kPlan, "", "NOT_FOUND"), 1), 1);
  EXPECT_EQ(WaitFor(Requests("/mirage.v1.Planner/ListPolicies", "", "OK"), 1), 1);
  const std::string text = registry_.Render();
  EXPECT_EQ(Sample(text, absl::StrCat("mirage_request_duration_seconds_count{method=\"", kPlan,
                                      "\",policy=\"fast\"}")),
            3);
  // Each PlanResponse's compute_us, in seconds.
  EXPECT_EQ(Sample(text, "mirage_planner_compute_seconds_count{policy=\"fast\"}"), 3);
  EXPECT_NEAR(Sample(text, "mirage_planner_compute_seconds_sum{policy=\"fast\"}"), 369e-6, 1e-12);
  // The in-flight gauge drops at the call's last hook, which can run just after the client has
  // its answer (failed once in CI).
  EXPECT_EQ(WaitFor(absl::StrCat("mirage_in_flight_requests{method=\"", kPlan, "\"}"), 0), 0);
  EXPECT_EQ(Sample(text, "mirage_streams_active"), 0);
}

TEST_F(MetricsInterceptorTest, UnimplementedAndHealthCallsAreCounted) {
  grpc::ClientContext context;
  v1::HallucinateResponse response;
  EXPECT_EQ(stub_->Hallucinate(&context, v1::HallucinateRequest(), &response).error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_EQ(WaitFor(Requests("/mirage.v1.Planner/Hallucinate", "", "UNIMPLEMENTED"), 1), 1);

  auto health = grpc::health::v1::Health::NewStub(channel_);
  grpc::ClientContext health_context;
  grpc::health::v1::HealthCheckRequest check;
  grpc::health::v1::HealthCheckResponse answer;
  ASSERT_TRUE(health->Check(&health_context, check, &answer).ok());
  EXPECT_EQ(WaitFor(Requests("/grpc.health.v1.Health/Check", "", "OK"), 1), 1);
}

TEST_F(MetricsInterceptorTest, UnknownMethodsAreCountedUnderOneLabel) {
  grpc::GenericStub generic(channel_);
  for (const char* method : {"/mirage.v1.Planner/Nope", "/no.such.Service/Call"}) {
    grpc::ClientContext context;
    grpc::ByteBuffer reply;
    std::promise<grpc::Status> done;
    generic.UnaryCall(&context, method, grpc::StubOptions(), nullptr, &reply,
                      [&done](grpc::Status s) { done.set_value(s); });
    // (A null request buffer is an empty message.)
    EXPECT_EQ(done.get_future().get().error_code(), grpc::StatusCode::UNIMPLEMENTED);
  }
  EXPECT_EQ(WaitFor(Requests(kUnknownMethodLabel, "", "UNIMPLEMENTED"), 2), 2);
  EXPECT_THAT(registry_.Render(), ::testing::Not(::testing::HasSubstr("Nope")));
}

// gRPC 1.51 refuses a request over the receive limit in its core, before a C++ call (and so an
// interceptor) exists: such calls cannot be counted here. If this starts failing, gRPC began to
// show them to interceptors: count them, and update the factory's comment.
TEST_F(MetricsInterceptorTest, OversizedRequestsNeverReachTheInterceptor) {
  grpc::ClientContext context;
  v1::PlanRequest request;
  request.set_policy("fast");
  request.mutable_scan()->mutable_ranges()->Resize(4096, 1.0f);  // 16 KiB > 4 KiB limit
  v1::PlanResponse response;
  EXPECT_EQ(stub_->Plan(&context, request, &response).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  ASSERT_TRUE(Plan("fast").ok());  // a later call is counted, the refused one is not
  EXPECT_EQ(WaitFor(Requests(kPlan, "fast", "OK"), 1), 1);
  EXPECT_THAT(registry_.Render(), ::testing::Not(::testing::HasSubstr("RESOURCE_EXHAUSTED")));
}

TEST_F(MetricsInterceptorTest, StreamsAreActiveWhileOpenAndCountedOnce) {
  grpc::ClientContext context;
  auto stream = stub_->PlanStream(&context);
  v1::PlanRequest request;
  request.set_policy("fast");
  v1::PlanResponse response;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(stream->Write(request));
    ASSERT_TRUE(stream->Read(&response));
  }
  std::string text = registry_.Render();
  EXPECT_EQ(Sample(text, "mirage_streams_active"), 1);
  EXPECT_EQ(Sample(text, absl::StrCat("mirage_in_flight_requests{method=\"", kPlanStream, "\"}")),
            1);
  ASSERT_TRUE(stream->WritesDone());
  ASSERT_TRUE(stream->Finish().ok());
  EXPECT_EQ(WaitFor(Requests(kPlanStream, "fast", "OK"), 1), 1);
  EXPECT_EQ(WaitFor("mirage_streams_active", 0), 0);
  text = registry_.Render();
  EXPECT_EQ(Sample(text, "mirage_planner_compute_seconds_count{policy=\"fast\"}"), 4);
  EXPECT_EQ(Sample(text, absl::StrCat("mirage_in_flight_requests{method=\"", kPlanStream, "\"}")),
            0);
}

TEST_F(MetricsInterceptorTest, InFlightAndDeadlineExceeded) {
  std::future<grpc::Status> slow = std::async(std::launch::async, [this] { return Plan("slow"); });
  const std::string in_flight = absl::StrCat("mirage_in_flight_requests{method=\"", kPlan, "\"}");
  EXPECT_EQ(WaitFor(in_flight, 1), 1);
  EXPECT_TRUE(slow.get().ok());
  EXPECT_EQ(WaitFor(in_flight, 0), 0);
  // The client gives up after 50 ms; the server finishes at 300 ms and sends OK into the void:
  // the call counts as the client saw it.
  EXPECT_EQ(Plan("slow", 50).error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(WaitFor(Requests(kPlan, "slow", "DEADLINE_EXCEEDED"), 1), 1);
  EXPECT_EQ(Sample(registry_.Render(), Requests(kPlan, "slow", "OK")), 1);
  EXPECT_EQ(WaitFor(in_flight, 0), 0);
}

}  // namespace
}  // namespace mirage::server::metrics
