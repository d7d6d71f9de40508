// `mirage health`: the standard gRPC health check (grpc.health.v1) of a server or one policy.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "client/commands/commands.h"
#include "client/commands/server_options.h"
#include "client/service/planner_client.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "proto/convert/grpc_status.h"

namespace mirage::client {

void RegisterHealth(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "health",
      "Check a planning server's health (grpc.health.v1): the whole server, or one policy.\n"
      "Prints SERVING or NOT_SERVING; exits 0 only when serving");
  struct Options {
    ChannelOptions server;
    std::string policy;
    double timeout = 5.0;
  };
  auto o = std::make_shared<Options>();
  AddServerOptions(cmd, &o->server);
  cmd->add_option("-p,--policy", o->policy, "A policy name (default: the whole server)");
  cmd->add_option("--timeout", o->timeout, "Deadline, seconds")->capture_default_str();
  cmd->callback([o, exit_code] {
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = MakeChannel(o->server);
    if (!channel.ok()) {
      std::fprintf(stderr, "mirage health: %s\n", std::string(channel.status().message()).c_str());
      *exit_code = 2;
      return;
    }
    auto stub = grpc::health::v1::Health::NewStub(*channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::milliseconds(static_cast<int64_t>(o->timeout * 1000)));
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(o->policy);
    grpc::health::v1::HealthCheckResponse response;
    const grpc::Status s = stub->Check(&context, request, &response);
    if (!s.ok()) {
      std::fprintf(
          stderr, "mirage health: %s\n",
          std::string(proto_convert::FromGrpcStatus(s, o->server.target).message()).c_str());
      *exit_code = 1;
      return;
    }
    const bool serving = response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
    std::printf(
        "%s%s%s\n", o->policy.empty() ? "" : o->policy.c_str(), o->policy.empty() ? "" : ": ",
        grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status()).c_str());
    *exit_code = serving ? 0 : 1;
  });
}

}  // namespace mirage::client
