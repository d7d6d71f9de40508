#ifndef MIRAGE_CLIENT_SERVICE_CHANNEL_H_
#define MIRAGE_CLIENT_SERVICE_CHANNEL_H_

#include <grpcpp/channel.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace mirage::client {

// How to reach a planning server: plaintext by default; TLS when a CA file is given (or 'tls'
// is set, with the system's roots); mutual TLS with a client certificate and key as well.
struct ChannelOptions {
  std::string target = "127.0.0.1:50051";  // host:port
  bool tls = false;
  std::string ca_file;      // PEM roots the server's certificate must chain to; implies tls
  std::string cert_file;    // PEM client certificate chain (mutual TLS)
  std::string key_file;     // its private key
  std::string server_name;  // expected name in the server's certificate (default: the host)
  // HTTP/2 keepalive ping interval, seconds; 0: none. The server permits pings every 5 s.
  double keepalive_s = 10.0;
  int max_message_bytes = 4 << 20;
  // gRPC load-balancing policy over the addresses the target resolves to: "round_robin" (each
  // call to the next ready address, so a DNS name with many A records - a Kubernetes headless
  // Service - or an "ipv4:A,B" list spreads per call) or "pick_first" (gRPC's own default: one
  // address per channel until it fails). A target with one address behaves the same in both.
  std::string load_balancing = "round_robin";

  bool uses_tls() const { return tls || !ca_file.empty() || !cert_file.empty(); }
};

// "round_robin" or "pick_first": the policies ChannelOptions::load_balancing takes.
bool IsLoadBalancingPolicy(absl::string_view name);

// A channel for 'options' (connecting lazily). 'channel_id' > 0 gives a channel of its own
// (its own TCP connection) even to the same target. InvalidArgument for a client certificate
// without its key (or the reverse) or an unknown load-balancing policy; FailedPrecondition naming a
// PEM file that cannot be read.
absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const ChannelOptions& options,
                                                           int channel_id = 0);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_SERVICE_CHANNEL_H_
