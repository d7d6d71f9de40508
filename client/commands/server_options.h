#ifndef MIRAGE_CLIENT_COMMANDS_SERVER_OPTIONS_H_
#define MIRAGE_CLIENT_COMMANDS_SERVER_OPTIONS_H_

#include <CLI/CLI.hpp>

#include "client/service/channel.h"

namespace mirage::client {

// The options of every command that talks to a server: -s/--server and the TLS files
// (--tls, --tls-ca, --tls-cert, --tls-key, --tls-server-name).
void AddServerOptions(CLI::App* cmd, ChannelOptions* options);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_SERVER_OPTIONS_H_
