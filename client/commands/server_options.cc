#include "client/commands/server_options.h"

#include <chrono>
#include <cstdint>

namespace mirage::client {

void AddServerOptions(CLI::App* cmd, ChannelOptions* o) {
  cmd->add_option("-s,--server", o->target, "host:port of a mirage-server")
      ->capture_default_str()
      ->group("Server");
  cmd->add_flag("--tls", o->tls, "Use TLS with the system's root certificates")->group("Server");
  cmd->add_option("--tls-ca", o->ca_file, "PEM CA the server's certificate must chain to (TLS)")
      ->check(CLI::ExistingFile)
      ->group("Server");
  cmd->add_option("--tls-cert", o->cert_file, "PEM client certificate (mutual TLS)")
      ->check(CLI::ExistingFile)
      ->group("Server");
  cmd->add_option("--tls-key", o->key_file, "PEM key of the client certificate")
      ->check(CLI::ExistingFile)
      ->group("Server");
  cmd->add_option(
         "--load-balancing", o->load_balancing,
         "round_robin: each call to the next address the server's name resolves to "
         "(a headless Service, dns:///NAME:PORT, ipv4:A:P,B:P); pick_first: one per channel")
      ->check(CLI::IsMember({"round_robin", "pick_first"}))
      ->capture_default_str()
      ->group("Server");
  cmd->add_option("--tls-server-name", o->server_name,
                  "Name expected in the server's certificate (default: the host of --server)")
      ->group("Server");
}

void SetDeadline(grpc::ClientContext* context, double timeout_s) {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
}

}  // namespace mirage::client
