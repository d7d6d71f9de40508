#ifndef MIRAGE_SERVER_SERVER_CONFIG_H_
#define MIRAGE_SERVER_SERVER_CONFIG_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/planning/planner_factory.h"

namespace mirage::server {

// Everything `mirage-server` is configured with (mirage.config.v1.ServerConfig), defaults
// filled in. config/server.textproto lists every field with its default.
struct ServerSettings {
  std::string address = "127.0.0.1:50051";
  std::string models_dir = "models";
  planning::PlannerConfig planner;

  struct Tls {
    std::string cert_file;  // empty: plaintext
    std::string key_file;
    std::string client_ca_file;  // non-empty: mutual TLS
    bool enabled() const { return !cert_file.empty(); }
    bool mutual() const { return !client_ca_file.empty(); }
  } tls;

  struct Keepalive {
    double time_s = 30.0;
    double timeout_s = 10.0;
    double min_client_ping_interval_s = 5.0;
    bool permit_without_calls = true;
    double max_connection_age_s = 0.0;  // 0: never
    double max_connection_age_grace_s = 10.0;
  } keepalive;

  struct Limits {
    int max_message_bytes = 4 << 20;
    int max_concurrent_streams = 100;
    int max_hallucinate_configurations = 512;
    int max_hallucinate_samples = 64;
    int max_concurrent_hallucinate = 1;
    int max_streams = 1024;  // PlanStream sessions at once, server-wide
    // gRPC's ResourceQuota (grpc::ResourceQuota on the ServerBuilder): the memory gRPC may
    // account for all connections and calls together, and the threads of the synchronous
    // methods.
    int64_t memory_quota_bytes = int64_t{128} << 20;
    int max_threads = 16;
  } limits;

  std::string metrics_address;  // empty: no /metrics

  enum class LogFormat { kText, kJson };
  std::string log_level = "info";
  LogFormat log_format = LogFormat::kText;

  bool reload_rpc = true;
  double drain_timeout_s = 5.0;

  // InvalidArgument naming the field for values out of range.
  absl::Status Validate() const;
};

// Parses text-proto (mirage.config.v1.ServerConfig) over the defaults. Unknown fields, syntax
// errors and invalid values are InvalidArgument naming 'name', the line or the field.
absl::StatusOr<ServerSettings> ParseServerConfig(absl::string_view text, absl::string_view name);

// Reads and parses a server config file; an empty path gives the defaults.
absl::StatusOr<ServerSettings> LoadServerConfig(const std::string& path);

}  // namespace mirage::server

#endif  // MIRAGE_SERVER_SERVER_CONFIG_H_
