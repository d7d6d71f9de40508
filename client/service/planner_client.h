#ifndef MIRAGE_CLIENT_SERVICE_PLANNER_CLIENT_H_
#define MIRAGE_CLIENT_SERVICE_PLANNER_CLIENT_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/service/channel.h"
#include "mirage/v1/planner_service.grpc.pb.h"

namespace mirage::client {

// A connection to a planning server (mirage.v1.Planner), every call with a deadline. Shared by
// the CLI's online commands and the robot bridge.
class PlannerClient {
 public:
  // 'target' is host:port, plaintext; the channel connects lazily.
  explicit PlannerClient(const std::string& target);
  // Over 'channel' (see MakeChannel); 'target' names the server in error messages.
  PlannerClient(std::shared_ptr<grpc::Channel> channel, std::string target);
  // A client for 'options' (TLS files read now): MakeChannel's errors.
  static absl::StatusOr<PlannerClient> Connect(const ChannelOptions& options);

  absl::StatusOr<v1::ListPoliciesResponse> ListPolicies(double timeout_s);
  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request, double timeout_s);
  // Hallucinated scans for a trajectory (inspection; a large answer takes a while to build).
  absl::StatusOr<v1::HallucinateResponse> Hallucinate(const v1::HallucinateRequest& request,
                                                      double timeout_s);

  const std::string& target() const { return target_; }
  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }

 private:
  std::string target_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Planner::Stub> stub_;
};

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_SERVICE_PLANNER_CLIENT_H_
