#ifndef MIRAGE_CLIENT_COMMANDS_SERVER_OPTIONS_H_
#define MIRAGE_CLIENT_COMMANDS_SERVER_OPTIONS_H_

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "absl/status/statusor.h"
#include "client/service/channel.h"

namespace mirage::client {

// The options of every command that talks to a server: -s/--server and the TLS files
// (--tls, --tls-ca, --tls-cert, --tls-key, --tls-server-name).
void AddServerOptions(CLI::App* cmd, ChannelOptions* options);

// A stub of 'Service' (a generated gRPC service class) over a channel for 'options'; see
// MakeChannel for 'channel_id' and the errors.
template <typename Service>
absl::StatusOr<std::unique_ptr<typename Service::Stub>> MakeStub(const ChannelOptions& options,
                                                                 int channel_id = 0) {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = MakeChannel(options, channel_id);
  if (!channel.ok()) return channel.status();
  return Service::NewStub(*channel);
}

// Sets the deadline of 'context' 'timeout_s' seconds from now (whole milliseconds).
void SetDeadline(grpc::ClientContext* context, double timeout_s);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_SERVER_OPTIONS_H_
