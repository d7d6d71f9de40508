#include "client/service/planner_client.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "proto/convert/grpc_status.h"

namespace mirage::client {
namespace {

void SetDeadline(grpc::ClientContext* context, double timeout_s) {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::microseconds(static_cast<int64_t>(timeout_s * 1e6)));
}

}  // namespace

PlannerClient::PlannerClient(const std::string& target)
    : target_(target),
      channel_(grpc::CreateChannel(target, grpc::InsecureChannelCredentials())),
      stub_(v1::Planner::NewStub(channel_)) {}

PlannerClient::PlannerClient(std::shared_ptr<grpc::Channel> channel, std::string target)
    : target_(std::move(target)),
      channel_(std::move(channel)),
      stub_(v1::Planner::NewStub(channel_)) {}

absl::StatusOr<PlannerClient> PlannerClient::Connect(const ChannelOptions& options) {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = MakeChannel(options);
  if (!channel.ok()) return channel.status();
  return PlannerClient(*std::move(channel), options.target);
}

absl::StatusOr<v1::ListPoliciesResponse> PlannerClient::ListPolicies(double timeout_s) {
  grpc::ClientContext context;
  SetDeadline(&context, timeout_s);
  v1::ListPoliciesResponse response;
  const grpc::Status s = stub_->ListPolicies(&context, v1::ListPoliciesRequest{}, &response);
  if (!s.ok()) return proto_convert::FromGrpcStatus(s, target_);
  return response;
}

absl::StatusOr<v1::PlanResponse> PlannerClient::Plan(const v1::PlanRequest& request,
                                                     double timeout_s) {
  grpc::ClientContext context;
  SetDeadline(&context, timeout_s);
  v1::PlanResponse response;
  const grpc::Status s = stub_->Plan(&context, request, &response);
  if (!s.ok()) return proto_convert::FromGrpcStatus(s, target_);
  return response;
}

absl::StatusOr<v1::HallucinateResponse> PlannerClient::Hallucinate(
    const v1::HallucinateRequest& request, double timeout_s) {
  grpc::ClientContext context;
  SetDeadline(&context, timeout_s);
  v1::HallucinateResponse response;
  const grpc::Status s = stub_->Hallucinate(&context, request, &response);
  if (!s.ok()) return proto_convert::FromGrpcStatus(s, target_);
  return response;
}

}  // namespace mirage::client
