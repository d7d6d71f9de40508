// `mirage reload`: asks a server to reload its models (mirage.v1.Admin/ReloadModels).
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "client/commands/commands.h"
#include "client/commands/server_options.h"
#include "client/service/planner_client.h"
#include "mirage/v1/admin_service.grpc.pb.h"
#include "proto/convert/grpc_status.h"

namespace mirage::client {

void RegisterReload(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "reload",
      "Ask a planning server to reload its models directory and planner config (as SIGHUP does)\n"
      "and wait for the outcome. On failure the server keeps its previous models; exits 1");
  struct Options {
    ChannelOptions server;
    double timeout = 60.0;
  };
  auto o = std::make_shared<Options>();
  AddServerOptions(cmd, &o->server);
  cmd->add_option("--timeout", o->timeout, "Deadline, seconds")->capture_default_str();
  cmd->callback([o, exit_code] {
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = MakeChannel(o->server);
    if (!channel.ok()) {
      std::fprintf(stderr, "mirage reload: %s\n", std::string(channel.status().message()).c_str());
      *exit_code = 2;
      return;
    }
    auto stub = v1::Admin::NewStub(*channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::milliseconds(static_cast<int64_t>(o->timeout * 1000)));
    v1::ReloadModelsResponse response;
    const grpc::Status s = stub->ReloadModels(&context, v1::ReloadModelsRequest{}, &response);
    if (!s.ok()) {
      std::fprintf(
          stderr, "mirage reload: %s\n",
          std::string(proto_convert::FromGrpcStatus(s, o->server.target).message()).c_str());
      *exit_code = 1;
      return;
    }
    std::printf("reloaded: generation %llu, %d policies in %.3f s\n",
                static_cast<unsigned long long>(response.generation()), response.policies_size(),
                response.load_seconds());
    for (const v1::Policy& p : response.policies()) {
      std::printf("  %-18s %s\n", p.name().c_str(), p.model_version().c_str());
    }
    *exit_code = 0;
  });
}

}  // namespace mirage::client
