// `mirage health`: the standard gRPC health check (grpc.health.v1) of a server or one policy.
#include <grpcpp/grpcpp.h>

#include <cstdio>
#include <memory>
#include <string>

#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/server_options.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "proto/convert/grpc_status.h"

namespace mirage::client {
namespace {

using grpc::health::v1::Health;
using grpc::health::v1::HealthCheckResponse;

constexpr char kCommand[] = "health";

struct HealthOptions {
  ChannelOptions server;
  std::string policy;  // empty: the whole server
  double timeout = 5.0;
};

// Prints "[POLICY: ]STATUS"; exits 0 only when SERVING, 1 when not or when the call fails, 2
// when no channel can be made.
int RunHealth(const HealthOptions& o) {
  absl::StatusOr<std::unique_ptr<Health::Stub>> stub = MakeStub<Health>(o.server);
  if (!stub.ok()) return ReportError(kCommand, stub.status(), 2);
  grpc::ClientContext context;
  SetDeadline(&context, o.timeout);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(o.policy);
  HealthCheckResponse response;
  const grpc::Status s = (*stub)->Check(&context, request, &response);
  if (!s.ok()) return ReportError(kCommand, proto_convert::FromGrpcStatus(s, o.server.target), 1);
  std::printf("%s%s%s\n", o.policy.empty() ? "" : o.policy.c_str(), o.policy.empty() ? "" : ": ",
              HealthCheckResponse::ServingStatus_Name(response.status()).c_str());
  return response.status() == HealthCheckResponse::SERVING ? 0 : 1;
}

}  // namespace

void RegisterHealth(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "health",
      "Check a planning server's health (grpc.health.v1): the whole server, or one policy.\n"
      "Prints SERVING or NOT_SERVING; exits 0 only when serving");
  auto options = std::make_shared<HealthOptions>();
  AddServerOptions(cmd, &options->server);
  cmd->add_option("-p,--policy", options->policy, "A policy name (default: the whole server)");
  cmd->add_option("--timeout", options->timeout, "Deadline, seconds")->capture_default_str();
  cmd->callback([options, exit_code] { *exit_code = RunHealth(*options); });
}

}  // namespace mirage::client
