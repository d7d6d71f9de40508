// End-to-end: Hallucinate through a real mirage-server process on port 0 equals the in-process
// core computation; oversized and bad requests get their codes.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/hallucination/trajectory_hallucination.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "proto/convert/hallucinate_request.h"
#include "tests/support/server_process.h"

namespace mirage {
namespace {

class HallucinateEndToEndTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string line;
    ASSERT_TRUE(server_.Start(MIRAGE_SERVER_BINARY,
                              {"--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line))
        << line;
    stub_ = v1::Planner::NewStub(
        grpc::CreateChannel(server_.target(), grpc::InsecureChannelCredentials()));
  }

  grpc::Status Call(const v1::HallucinateRequest& request, v1::HallucinateResponse* response,
                    std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + timeout);
    return stub_->Hallucinate(&context, request, response);
  }

  // 'seconds' of an S-curve at 25 Hz, as commands.
  static v1::HallucinateRequest SCurve(v1::Technique technique, double seconds) {
    v1::HallucinateRequest r;
    r.set_technique(technique);
    r.mutable_trajectory()->set_dt(0.04);
    for (int i = 0; i < static_cast<int>(seconds / 0.04); ++i) {
      v1::Twist2D* c = r.mutable_trajectory()->add_commands();
      c->set_v(0.6);
      c->set_w(std::sin(0.05 * i));
    }
    return r;
  }

  // What the core computes in-process for 'request' with the server's default settings.
  static v1::HallucinateResponse InProcess(const v1::HallucinateRequest& request) {
    const hallucination::HallucinationConfig defaults;
    absl::StatusOr<proto_convert::HallucinateQuery> q =
        proto_convert::ToHallucinateQuery(request, defaults, proto_convert::HallucinateLimits{});
    EXPECT_TRUE(q.ok()) << q.status();
    v1::HallucinateResponse out;
    if (!q.ok()) return out;
    proto_convert::ToHallucinateResponseHeader(q->config, &out);
    EXPECT_TRUE(hallucination::HallucinateConfigurations(
                    q->trajectory, q->configurations, q->config, q->samples, q->seed,
                    [&](const hallucination::ConfigurationHallucination& c) {
                      proto_convert::ToHallucinatedConfiguration(c, q->include_geometry,
                                                                 out.add_configurations());
                      return absl::OkStatus();
                    })
                    .ok());
    return out;
  }

  testing::ServerProcess server_;
  std::unique_ptr<v1::Planner::Stub> stub_;
};

TEST_F(HallucinateEndToEndTest, MinimalThroughGrpcEqualsTheInProcessCore) {
  v1::HallucinateRequest request = SCurve(v1::TECHNIQUE_MINIMAL, 12.0);
  request.set_samples(4);
  request.set_seed(123);
  request.set_max_configurations(10);
  request.set_include_geometry(true);
  v1::HallucinateResponse response;
  const grpc::Status s = Call(request, &response);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_EQ(response.configurations_size(), 10);
  EXPECT_EQ(response.lidar().beams(), 720);
  EXPECT_EQ(response.configurations(0).index(), 0u);
  EXPECT_EQ(response.configurations(0).samples_size(), 4 * 720);
  EXPECT_GT(response.configurations(0).plan_size(), 10);
  EXPECT_EQ(response.SerializeAsString(), InProcess(request).SerializeAsString());
  // The same seed gives the same answer; another seed other samples, the same envelopes.
  v1::HallucinateResponse again;
  ASSERT_TRUE(Call(request, &again).ok());
  EXPECT_EQ(again.SerializeAsString(), response.SerializeAsString());
  request.set_seed(124);
  ASSERT_TRUE(Call(request, &again).ok());
  auto values = [](const google::protobuf::RepeatedField<float>& f) {
    return std::vector<float>(f.begin(), f.end());
  };
  EXPECT_NE(values(again.configurations(3).samples()),
            values(response.configurations(3).samples()));
  EXPECT_EQ(values(again.configurations(3).max_ranges()),
            values(response.configurations(3).max_ranges()));
}

TEST_F(HallucinateEndToEndTest, MostConstrainedFromPosesEqualsTheInProcessCore) {
  v1::HallucinateRequest request;
  request.set_technique(v1::TECHNIQUE_MOST_CONSTRAINED);
  request.mutable_trajectory()->set_dt(0.05);
  for (int i = 0; i < 200; ++i) {  // a circle of radius 2 m at 0.5 m/s, odometry frame
    const double a = 0.0125 * i;
    v1::Pose2D* p = request.mutable_trajectory()->add_poses();
    p->set_x(3.0 + 2.0 * std::sin(a));
    p->set_y(-1.0 + 2.0 - 2.0 * std::cos(a));
    p->set_yaw(a);
  }
  v1::LidarLayout* l = request.mutable_lidar();
  l->set_beams(181);
  l->set_angle_min(-M_PI / 2);
  l->set_angle_increment(M_PI / 180);
  l->set_range_max(4.0);
  v1::HallucinateResponse response;
  const grpc::Status s = Call(request, &response);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_GT(response.configurations_size(), 50);
  EXPECT_EQ(response.lidar().beams(), 181);
  EXPECT_EQ(response.configurations(0).ranges_size(), 181);
  EXPECT_EQ(response.configurations(0).max_ranges_size(), 0);
  EXPECT_NEAR(response.configurations(0).pose().x(), 3.0, 1e-12);
  EXPECT_NEAR(response.configurations(0).velocity().v(), 0.5, 1e-6);
  EXPECT_EQ(response.SerializeAsString(), InProcess(request).SerializeAsString());
}

TEST_F(HallucinateEndToEndTest, AnOversizedAnswerIsResourceExhausted) {
  v1::HallucinateRequest request = SCurve(v1::TECHNIQUE_MINIMAL, 60.0);
  request.set_samples(64);
  request.set_max_configurations(512);
  v1::HallucinateResponse response;
  grpc::Status s = Call(request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("fewer configurations"), std::string::npos) << s.error_message();
  // What the message suggests fits.
  request.set_samples(2);
  request.set_max_configurations(40);
  s = Call(request, &response);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(response.configurations_size(), 40);
}

TEST_F(HallucinateEndToEndTest, BadRequestsAreInvalidArgumentNamingTheField) {
  v1::HallucinateRequest request = SCurve(v1::TECHNIQUE_MOST_CONSTRAINED, 10.0);
  request.set_samples(3);
  v1::HallucinateResponse response;
  grpc::Status s = Call(request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("samples"), std::string::npos) << s.error_message();
  request = SCurve(v1::TECHNIQUE_MINIMAL, 1.0);
  s = Call(request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("trajectory"), std::string::npos) << s.error_message();
  request = SCurve(v1::TECHNIQUE_UNSPECIFIED, 10.0);
  s = Call(request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("technique"), std::string::npos) << s.error_message();
}

TEST_F(HallucinateEndToEndTest, AnExpiredDeadlineLeavesTheServerServing) {
  v1::HallucinateRequest request = SCurve(v1::TECHNIQUE_MINIMAL, 200.0);
  request.set_max_configurations(512);
  v1::HallucinateResponse response;
  const grpc::Status s = Call(request, &response, std::chrono::milliseconds(5));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  // The server notices the expiry between two configurations; until then the abandoned call
  // still holds the one Hallucinate slot and others are told to retry (RESOURCE_EXHAUSTED), as
  // a client would, briefly.
  request.set_max_configurations(2);
  grpc::Status next;
  for (int attempt = 0; attempt < 100; ++attempt) {
    response.Clear();
    next = Call(request, &response);
    if (next.error_code() != grpc::StatusCode::RESOURCE_EXHAUSTED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(next.ok()) << next.error_message();
  EXPECT_EQ(response.configurations_size(), 2);
}

TEST_F(HallucinateEndToEndTest, OnlyOneComputesAtOnceTheRestAreToldToRetry) {
  v1::HallucinateRequest big = SCurve(v1::TECHNIQUE_MINIMAL, 200.0);
  big.set_max_configurations(512);
  std::atomic<bool> done{false};
  grpc::Status big_status;
  std::thread worker([&] {
    // A small one may take the slot first (seen under ASan): the big one retries, as told.
    for (int attempt = 0; attempt < 200; ++attempt) {
      v1::HallucinateResponse response;
      big_status = Call(big, &response);
      if (big_status.error_code() != grpc::StatusCode::RESOURCE_EXHAUSTED) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    done = true;
  });
  v1::HallucinateRequest small = SCurve(v1::TECHNIQUE_MOST_CONSTRAINED, 5.0);
  small.set_max_configurations(1);
  bool refused = false;
  std::string message;
  while (!done && !refused) {
    v1::HallucinateResponse response;
    const grpc::Status s = Call(small, &response);
    if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
      refused = true;
      message = s.error_message();
    }
  }
  worker.join();
  EXPECT_TRUE(big_status.ok()) << big_status.error_message();
  EXPECT_TRUE(refused) << "the big request finished before a second one was refused";
  EXPECT_NE(message.find("retry later"), std::string::npos) << message;
  v1::HallucinateResponse response;
  EXPECT_TRUE(Call(small, &response).ok());  // free again
}

}  // namespace
}  // namespace mirage
