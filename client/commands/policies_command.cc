// `mirage policies`: what a planning server answers for.
#include <cstdio>
#include <memory>

#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/server_options.h"
#include "client/service/planner_client.h"

namespace mirage::client {
namespace {

struct PoliciesOptions {
  ChannelOptions server;
  double timeout = 5.0;
};

// Prints a table of the server's policies; exits 1 when there is no answer (a channel that
// cannot be made included).
int RunPolicies(const PoliciesOptions& o) {
  absl::StatusOr<PlannerClient> client = PlannerClient::Connect(o.server);
  absl::StatusOr<v1::ListPoliciesResponse> r =
      client.ok() ? client->ListPolicies(o.timeout) : client.status();
  if (!r.ok()) return ReportError("policies", r.status(), 1);
  std::printf("%-18s %-5s %-7s %-6s %s\n", "policy", "kind", "safety", "beams", "model version");
  for (const v1::Policy& p : r->policies()) {
    std::printf("%-18s %-5s %-7s %-6d %s\n", p.name().c_str(), p.kind().c_str(),
                p.safety() ? "yes" : "no", p.lidar().beams(), p.model_version().c_str());
  }
  return 0;
}

}  // namespace

void RegisterPolicies(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "policies", "List a planning server's policies: name, kind, LiDAR layout, model version");
  auto options = std::make_shared<PoliciesOptions>();
  AddServerOptions(cmd, &options->server);
  cmd->add_option("--timeout", options->timeout, "Deadline, seconds")->capture_default_str();
  cmd->callback([options, exit_code] { *exit_code = RunPolicies(*options); });
}

}  // namespace mirage::client
