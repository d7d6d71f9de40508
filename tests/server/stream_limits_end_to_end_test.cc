// End-to-end: the bounds on PlanStream sessions of a real mirage-server. limits.max_streams
// bounds the sessions open at once over all connections (more are answered UNAVAILABLE at once,
// and the bridge's link opens its session on another replica); limits.max_concurrent_streams
// bounds one connection (HTTP/2: more wait in the client until one ends, none fails).
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mirage/v1/planner_service.grpc.pb.h"
#include "robot_bridge/planner_link.h"
#include "tests/support/open_plan_request.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

std::chrono::system_clock::time_point In(std::chrono::milliseconds d) {
  return std::chrono::system_clock::now() + d;
}

// A channel of its own: gRPC shares connections between channels with equal arguments, and
// these tests need to know which streams share one.
std::shared_ptr<grpc::Channel> Connection(const std::string& target, int id) {
  grpc::ChannelArguments args;
  args.SetInt("mirage.test.connection", id);
  return grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
}

// One PlanStream session (the robot's side of it).
class Session {
 public:
  explicit Session(const std::shared_ptr<grpc::Channel>& channel)
      : stub_(v1::Planner::NewStub(channel)) {
    context_.set_deadline(In(seconds(30)));
    stream_ = stub_->PlanStream(&context_);
  }
  // One cycle: a request and its answer.
  bool Cycle() {
    v1::PlanResponse response;
    return stream_->Write(testing::OpenPlanRequest("hlsd-1.0")) && stream_->Read(&response) &&
           response.has_cmd();
  }
  // Ends the session from the robot's side; the server's status.
  grpc::Status Close() {
    stream_->WritesDone();
    return stream_->Finish();
  }
  // The status of a session the server ended (after a Cycle() that failed).
  grpc::Status Status() { return stream_->Finish(); }

 private:
  std::unique_ptr<v1::Planner::Stub> stub_;
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::PlanRequest, v1::PlanResponse>> stream_;
};

// A session on connection 'id' that has completed a cycle, retried for up to 5 s while the
// server refuses it as at capacity (UNAVAILABLE: it has not yet seen an earlier session end);
// null if it never got in.
std::unique_ptr<Session> OpenWhenFree(const std::string& target, int id) {
  const auto until = std::chrono::steady_clock::now() + seconds(5);
  while (std::chrono::steady_clock::now() < until) {
    auto session = std::make_unique<Session>(Connection(target, id));
    if (session->Cycle()) return session;
    EXPECT_EQ(session->Status().error_code(), grpc::StatusCode::UNAVAILABLE);
    std::this_thread::sleep_for(milliseconds(20));
  }
  return nullptr;
}

class StreamLimitsEndToEndTest : public ::testing::Test {
 protected:
  // A server with 'limits' (a textproto limits block's body).
  void Start(testing::ServerProcess* server, const std::string& limits) {
    const std::string config = dir_.path() + "/server" + std::to_string(configs_++) + ".textproto";
    std::ofstream(config) << "limits { " << limits << " }\n";
    std::string line;
    ASSERT_TRUE(server->Start(
        MIRAGE_SERVER_BINARY,
        {"--config", config, "--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line))
        << line;
  }

  testing::ScopedTestDir dir_;
  int configs_ = 0;
};

TEST_F(StreamLimitsEndToEndTest, SessionsPastMaxStreamsAreRefusedOverEveryConnection) {
  testing::ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(Start(&server, "max_streams: 3"));
  std::vector<std::unique_ptr<Session>> open;
  for (int i = 0; i < 3; ++i) {
    open.push_back(std::make_unique<Session>(Connection(server.target(), i)));
    ASSERT_TRUE(open.back()->Cycle()) << "session " << i;
  }
  // A fourth on a new connection, and one on a connection that already holds a session.
  for (int id : {3, 0}) {
    Session refused(Connection(server.target(), id));
    EXPECT_FALSE(refused.Cycle());
    const grpc::Status s = refused.Status();
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << s.error_message();
    EXPECT_NE(s.error_message().find("at capacity"), std::string::npos) << s.error_message();
    EXPECT_NE(s.error_message().find("another replica"), std::string::npos) << s.error_message();
  }
  // The open sessions are untouched by the refusals.
  for (auto& session : open) EXPECT_TRUE(session->Cycle());
  // One ends: its place is free again (once the server has seen the end).
  EXPECT_TRUE(open[1]->Close().ok());
  open.erase(open.begin() + 1);
  std::unique_ptr<Session> next = OpenWhenFree(server.target(), 4);
  EXPECT_NE(next, nullptr) << "a closed session frees its place";
  if (next != nullptr) open.push_back(std::move(next));
  for (auto& session : open) EXPECT_TRUE(session->Close().ok());
  // Unary Plan is not a session: it is answered while the sessions are full. (The server sees
  // the closes above a moment after they return: each new session waits for its place.)
  std::vector<std::unique_ptr<Session>> full;
  for (int id : {5, 6, 7}) {
    full.push_back(OpenWhenFree(server.target(), id));
    ASSERT_NE(full.back(), nullptr) << "session on connection " << id;
  }
  auto stub = v1::Planner::NewStub(Connection(server.target(), 8));
  grpc::ClientContext context;
  context.set_deadline(In(seconds(10)));
  v1::PlanResponse response;
  EXPECT_TRUE(stub->Plan(&context, testing::OpenPlanRequest("hlsd-1.0"), &response).ok());
  for (auto& session : full) EXPECT_TRUE(session->Close().ok());
}

TEST_F(StreamLimitsEndToEndTest, StreamsPastOneConnectionsLimitWaitForAPlaceAndNoneFails) {
  testing::ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(Start(&server, "max_concurrent_streams: 2"));
  const std::shared_ptr<grpc::Channel> connection = Connection(server.target(), 0);
  Session first(connection);
  Session second(connection);
  ASSERT_TRUE(first.Cycle());
  ASSERT_TRUE(second.Cycle());
  // A third on the same connection waits for a place (the client holds it back; the sync API
  // blocks in opening it)...
  std::unique_ptr<Session> third;
  std::future<bool> cycle = std::async(std::launch::async, [&] {
    third = std::make_unique<Session>(connection);
    return third->Cycle();
  });
  EXPECT_EQ(cycle.wait_for(milliseconds(500)), std::future_status::timeout)
      << "a third stream on one connection ran past max_concurrent_streams = 2";
  // ...while another connection is not held back by it.
  Session elsewhere(Connection(server.target(), 1));
  EXPECT_TRUE(elsewhere.Cycle());
  // Once one of the two ends, the third gets its place and its answer.
  EXPECT_TRUE(first.Close().ok());
  ASSERT_EQ(cycle.wait_for(seconds(10)), std::future_status::ready);
  EXPECT_TRUE(cycle.get());
  EXPECT_TRUE(third->Close().ok());
  EXPECT_TRUE(second.Close().ok());
  EXPECT_TRUE(elsewhere.Close().ok());
}

// What the limit is for: a robot whose replica is full opens its session on another, with no
// failed cycle.
TEST_F(StreamLimitsEndToEndTest, TheBridgeOpensItsSessionOnAnotherReplicaWhenOneIsFull) {
  testing::ServerProcess full;
  testing::ServerProcess spare;
  ASSERT_NO_FATAL_FAILURE(Start(&full, "max_streams: 1"));
  ASSERT_NO_FATAL_FAILURE(Start(&spare, "max_streams: 1"));
  Session holder(Connection(full.target(), 0));
  ASSERT_TRUE(holder.Cycle());
  robot_bridge::PlannerLinkOptions options;
  options.servers = {full.target(), spare.target()};
  options.stream = true;
  absl::StatusOr<std::unique_ptr<robot_bridge::PlannerLink>> link =
      robot_bridge::PlannerLink::Create(options);
  ASSERT_TRUE(link.ok()) << link.status();
  EXPECT_EQ((*link)->WaitForConnected(std::chrono::steady_clock::now() + seconds(5)), 2);
  for (int k = 0; k < 10; ++k) {
    absl::StatusOr<v1::PlanResponse> r = (*link)->Plan(
        testing::OpenPlanRequest("hlsd-1.0"), std::chrono::steady_clock::now() + seconds(5));
    ASSERT_TRUE(r.ok()) << "cycle " << k << ": " << r.status();
    EXPECT_EQ((*link)->last_server(), spare.target());
  }
  const robot_bridge::PlannerLinkStats stats = (*link)->stats();
  EXPECT_EQ(stats.failed, 0);
  EXPECT_GE(stats.replicas[0].failures, 1) << "the full replica was tried and refused";
  EXPECT_TRUE(holder.Close().ok());
}

}  // namespace
}  // namespace mirage
