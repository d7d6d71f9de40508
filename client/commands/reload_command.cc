// `mirage reload`: asks a server to reload its models (mirage.v1.Admin/ReloadModels).
#include <grpcpp/grpcpp.h>

#include <cstdio>
#include <memory>

#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/server_options.h"
#include "mirage/v1/admin_service.grpc.pb.h"
#include "proto/convert/grpc_status.h"

namespace mirage::client {
namespace {

constexpr char kCommand[] = "reload";

struct ReloadOptions {
  ChannelOptions server;
  double timeout = 60.0;
};

// Prints the new generation and its policies; exits 1 when the reload fails (the server keeps
// its previous models), 2 when no channel can be made.
int RunReload(const ReloadOptions& o) {
  absl::StatusOr<std::unique_ptr<v1::Admin::Stub>> stub = MakeStub<v1::Admin>(o.server);
  if (!stub.ok()) return ReportError(kCommand, stub.status(), 2);
  grpc::ClientContext context;
  SetDeadline(&context, o.timeout);
  v1::ReloadModelsResponse response;
  const grpc::Status s = (*stub)->ReloadModels(&context, v1::ReloadModelsRequest{}, &response);
  if (!s.ok()) return ReportError(kCommand, proto_convert::FromGrpcStatus(s, o.server.target), 1);
  std::printf("reloaded: generation %llu, %d policies in %.3f s\n",
              static_cast<unsigned long long>(response.generation()), response.policies_size(),
              response.load_seconds());
  for (const v1::Policy& p : response.policies()) {
    std::printf("  %-18s %s\n", p.name().c_str(), p.model_version().c_str());
  }
  return 0;
}

}  // namespace

void RegisterReload(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "reload",
      "Ask a planning server to reload its models directory and planner config (as SIGHUP does)\n"
      "and wait for the outcome. On failure the server keeps its previous models; exits 1");
  auto options = std::make_shared<ReloadOptions>();
  AddServerOptions(cmd, &options->server);
  cmd->add_option("--timeout", options->timeout, "Deadline, seconds")->capture_default_str();
  cmd->callback([options, exit_code] { *exit_code = RunReload(*options); });
}

}  // namespace mirage::client
