#include "server/transport.h"

#include <grpc/grpc.h>
#include <grpcpp/resource_quota.h>
#include <grpcpp/security/server_credentials.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/atomic_file.h"

namespace mirage::server {
namespace {

// The PEM text of 'path' ('what' names it in errors).
absl::StatusOr<std::string> ReadPem(const std::string& path, const char* what) {
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("tls.", what, " '", path, "': ", text.status().message()));
  }
  if (!absl::StrContains(*text, "-----BEGIN ")) {
    return absl::FailedPreconditionError(
        absl::StrCat("tls.", what, " '", path, "' is not a PEM file"));
  }
  return text;
}

int Millis(double seconds) {
  return static_cast<int>(std::min(std::round(seconds * 1000.0), 2147483647.0));
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerSettings::Tls& tls) {
  if (!tls.enabled()) return grpc::InsecureServerCredentials();
  absl::StatusOr<std::string> cert = ReadPem(tls.cert_file, "cert_file");
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadPem(tls.key_file, "key_file");
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions options(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  options.pem_key_cert_pairs.push_back({*std::move(key), *std::move(cert)});
  if (tls.mutual()) {
    absl::StatusOr<std::string> ca = ReadPem(tls.client_ca_file, "client_ca_file");
    if (!ca.ok()) return ca.status();
    options.pem_root_certs = *std::move(ca);
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

void ApplyTransportSettings(const ServerSettings& settings, grpc::ServerBuilder* builder) {
  builder->SetMaxReceiveMessageSize(settings.limits.max_message_bytes);
  builder->SetMaxSendMessageSize(settings.limits.max_message_bytes);
  builder->AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS,
                              settings.limits.max_concurrent_streams);
  const ServerSettings::Keepalive& k = settings.keepalive;
  builder->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, Millis(k.time_s));
  builder->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, Millis(k.timeout_s));
  builder->AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS,
                              k.permit_without_calls ? 1 : 0);
  builder->AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                              Millis(k.min_client_ping_interval_s));
  // The server's own keepalive pings are not limited by how much data flows.
  builder->AddChannelArgument(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  // The bound on what a flood of connections and calls can make gRPC allocate, and on the
  // threads of the synchronous methods. The builder keeps a reference to the quota.
  grpc::ResourceQuota quota("mirage-server");
  quota.Resize(static_cast<size_t>(settings.limits.memory_quota_bytes));
  quota.SetMaxThreads(settings.limits.max_threads);
  builder->SetResourceQuota(quota);
  if (k.max_connection_age_s > 0.0) {
    builder->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, Millis(k.max_connection_age_s));
    builder->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS,
                                Millis(k.max_connection_age_grace_s));
  }
}

}  // namespace mirage::server
