#ifndef MIRAGE_SERVER_TRANSPORT_H_
#define MIRAGE_SERVER_TRANSPORT_H_

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <memory>

#include "absl/status/statusor.h"
#include "server/server_config.h"

namespace mirage::server {

// Plaintext, TLS, or mutual TLS (clients must present a certificate that chains to
// client_ca_file) from the PEM files of 'tls'. FailedPrecondition naming the file when one
// cannot be read or is not PEM.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerSettings::Tls& tls);

// Message size, concurrent streams and keepalive settings on 'builder', and gRPC's
// ResourceQuota (limits.memory_quota_bytes, limits.max_threads).
void ApplyTransportSettings(const ServerSettings& settings, grpc::ServerBuilder* builder);

}  // namespace mirage::server

#endif  // MIRAGE_SERVER_TRANSPORT_H_
