// `mirage policies`: what a planning server answers for.
#include <cstdio>
#include <string>

#include "client/commands/commands.h"
#include "client/commands/server_options.h"
#include "client/service/planner_client.h"

namespace mirage::client {

void RegisterPolicies(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "policies", "List a planning server's policies: name, kind, LiDAR layout, model version");
  auto server = std::make_shared<ChannelOptions>();
  auto timeout = std::make_shared<double>(5.0);
  AddServerOptions(cmd, server.get());
  cmd->add_option("--timeout", *timeout, "Deadline, seconds")->capture_default_str();
  cmd->callback([server, timeout, exit_code] {
    absl::StatusOr<PlannerClient> client = PlannerClient::Connect(*server);
    absl::StatusOr<v1::ListPoliciesResponse> r =
        client.ok() ? client->ListPolicies(*timeout) : client.status();
    if (!r.ok()) {
      std::fprintf(stderr, "mirage policies: %s\n", std::string(r.status().message()).c_str());
      *exit_code = 1;
      return;
    }
    std::printf("%-18s %-5s %-7s %-6s %s\n", "policy", "kind", "safety", "beams", "model version");
    for (const v1::Policy& p : r->policies()) {
      std::printf("%-18s %-5s %-7s %-6d %s\n", p.name().c_str(), p.kind().c_str(),
                  p.safety() ? "yes" : "no", p.lidar().beams(), p.model_version().c_str());
    }
    *exit_code = 0;
  });
}

}  // namespace mirage::client
