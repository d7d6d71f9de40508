#include "server/server_config.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/atomic_file.h"
#include "logging/logging.h"
#include "mirage/config/v1/server.pb.h"
#include "proto/convert/config_text.h"
#include "proto/convert/planner_config.h"

namespace mirage::server {
namespace {

namespace pb = ::mirage::config::v1;

// "host:port" with a port in [0, 65535] (0: any free port).
bool IsAddress(const std::string& address) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) return false;
  const std::string port = address.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return false;
  return std::stoi(port) <= 65535;
}

// The smallest quota, 16 MiB, is what gRPC 1.51 counts for 1024 robots' connections and
// sessions (measured: docs/service.md); below it gRPC reclaims from normal service. The largest
// (1 TiB) only catches unit mistakes.
constexpr int64_t kMinMemoryQuotaBytes = int64_t{16} << 20;
constexpr int64_t kMaxMemoryQuotaBytes = int64_t{1} << 40;
// gRPC's sync server keeps a thread polling for calls; 4 leave room for it, a ListPolicies, a
// reload and a reflection stream besides the Hallucinate calls.
constexpr int kMinThreads = 4;

absl::Status Positive(const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, " must be > 0 (got ", value, ")"));
}

}  // namespace

absl::Status ServerSettings::Validate() const {
  if (!IsAddress(address)) {
    return absl::InvalidArgumentError(
        absl::StrCat("address '", address, "' is not host:port with a port in [0, 65535]"));
  }
  if (models_dir.empty()) return absl::InvalidArgumentError("models_dir is empty");
  if (tls.cert_file.empty() != tls.key_file.empty()) {
    return absl::InvalidArgumentError("tls: cert_file and key_file go together");
  }
  if (tls.mutual() && !tls.enabled()) {
    return absl::InvalidArgumentError("tls.client_ca_file needs tls.cert_file and tls.key_file");
  }
  for (const auto& [field, value] :
       {std::pair<const char*, double>{"keepalive.time_s", keepalive.time_s},
        {"keepalive.timeout_s", keepalive.timeout_s},
        {"keepalive.min_client_ping_interval_s", keepalive.min_client_ping_interval_s},
        {"keepalive.max_connection_age_grace_s", keepalive.max_connection_age_grace_s},
        {"drain_timeout_s", drain_timeout_s}}) {
    if (absl::Status s = Positive(field, value); !s.ok()) return s;
  }
  if (!std::isfinite(keepalive.max_connection_age_s) || keepalive.max_connection_age_s < 0.0) {
    return absl::InvalidArgumentError("keepalive.max_connection_age_s must be >= 0 (0: never)");
  }
  if (limits.max_message_bytes < 1024 || limits.max_message_bytes > (64 << 20)) {
    return absl::InvalidArgumentError(
        absl::StrCat("limits.max_message_bytes must be in [1024, 67108864] (got ",
                     limits.max_message_bytes, ")"));
  }
  if (limits.max_concurrent_streams < 1) {
    return absl::InvalidArgumentError("limits.max_concurrent_streams must be >= 1");
  }
  if (limits.max_streams < 1 || limits.max_streams > 1000000) {
    return absl::InvalidArgumentError(
        absl::StrCat("limits.max_streams must be in [1, 1000000] (got ", limits.max_streams, ")"));
  }
  if (limits.memory_quota_bytes < kMinMemoryQuotaBytes ||
      limits.memory_quota_bytes > kMaxMemoryQuotaBytes) {
    return absl::InvalidArgumentError(absl::StrCat("limits.memory_quota_bytes must be in [",
                                                   kMinMemoryQuotaBytes, ", ", kMaxMemoryQuotaBytes,
                                                   "] (got ", limits.memory_quota_bytes, ")"));
  }
  if (limits.memory_quota_bytes < 4 * int64_t{limits.max_message_bytes}) {
    return absl::InvalidArgumentError(absl::StrCat(
        "limits.memory_quota_bytes (", limits.memory_quota_bytes,
        ") must be at least 4 * limits.max_message_bytes (", 4 * int64_t{limits.max_message_bytes},
        "): a few messages of the largest size must fit"));
  }
  if (limits.max_threads < kMinThreads || limits.max_threads > 100000) {
    return absl::InvalidArgumentError(absl::StrCat("limits.max_threads must be in [", kMinThreads,
                                                   ", 100000] (got ", limits.max_threads, ")"));
  }
  if (limits.max_threads < limits.max_concurrent_hallucinate + kMinThreads) {
    return absl::InvalidArgumentError(absl::StrCat(
        "limits.max_threads (", limits.max_threads, ") must be at least ", kMinThreads,
        " more than limits.max_concurrent_hallucinate (", limits.max_concurrent_hallucinate,
        "): each Hallucinate computing holds a thread, and the other synchronous methods need "
        "theirs"));
  }
  if (limits.max_hallucinate_configurations < 1 || limits.max_hallucinate_configurations > 4096) {
    return absl::InvalidArgumentError("limits.max_hallucinate_configurations must be in [1, 4096]");
  }
  if (limits.max_hallucinate_samples < 0 || limits.max_hallucinate_samples > 1024) {
    return absl::InvalidArgumentError("limits.max_hallucinate_samples must be in [0, 1024]");
  }
  if (limits.max_concurrent_hallucinate < 1 || limits.max_concurrent_hallucinate > 64) {
    return absl::InvalidArgumentError("limits.max_concurrent_hallucinate must be in [1, 64]");
  }
  if (!metrics_address.empty() && !IsAddress(metrics_address)) {
    return absl::InvalidArgumentError(
        absl::StrCat("metrics.address '", metrics_address, "' is not host:port"));
  }
  if (!logging::IsLevelName(log_level)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "log.level '", log_level, "' is not one of trace, debug, info, warn, error, off"));
  }
  return absl::OkStatus();
}

absl::StatusOr<ServerSettings> ParseServerConfig(absl::string_view text, absl::string_view name) {
  pb::ServerConfig m;
  if (absl::Status s = proto_convert::ParseConfigText(text, name, &m); !s.ok()) return s;
  ServerSettings c;
  MIRAGE_APPLY(m, address, c.address);
  MIRAGE_APPLY(m, models_dir, c.models_dir);
  absl::StatusOr<planning::PlannerConfig> planner =
      proto_convert::ApplyPlannerConfig(m.planner(), absl::StrCat(name, ": planner"), c.planner);
  if (!planner.ok()) return planner.status();
  c.planner = *std::move(planner);
  MIRAGE_APPLY(m.tls(), cert_file, c.tls.cert_file);
  MIRAGE_APPLY(m.tls(), key_file, c.tls.key_file);
  MIRAGE_APPLY(m.tls(), client_ca_file, c.tls.client_ca_file);
  const pb::KeepaliveConfig& k = m.keepalive();
  MIRAGE_APPLY(k, time_s, c.keepalive.time_s);
  MIRAGE_APPLY(k, timeout_s, c.keepalive.timeout_s);
  MIRAGE_APPLY(k, min_client_ping_interval_s, c.keepalive.min_client_ping_interval_s);
  MIRAGE_APPLY(k, permit_without_calls, c.keepalive.permit_without_calls);
  MIRAGE_APPLY(k, max_connection_age_s, c.keepalive.max_connection_age_s);
  MIRAGE_APPLY(k, max_connection_age_grace_s, c.keepalive.max_connection_age_grace_s);
  const pb::ServerLimitsConfig& l = m.limits();
  MIRAGE_APPLY(l, max_message_bytes, c.limits.max_message_bytes);
  MIRAGE_APPLY(l, max_concurrent_streams, c.limits.max_concurrent_streams);
  MIRAGE_APPLY(l, max_hallucinate_configurations, c.limits.max_hallucinate_configurations);
  MIRAGE_APPLY(l, max_hallucinate_samples, c.limits.max_hallucinate_samples);
  MIRAGE_APPLY(l, max_concurrent_hallucinate, c.limits.max_concurrent_hallucinate);
  MIRAGE_APPLY(l, max_streams, c.limits.max_streams);
  MIRAGE_APPLY(l, memory_quota_bytes, c.limits.memory_quota_bytes);
  MIRAGE_APPLY(l, max_threads, c.limits.max_threads);
  MIRAGE_APPLY(m.metrics(), address, c.metrics_address);
  MIRAGE_APPLY(m.log(), level, c.log_level);
  if (m.log().format() == pb::LogConfig::FORMAT_JSON) {
    c.log_format = ServerSettings::LogFormat::kJson;
  }
  MIRAGE_APPLY(m.admin(), reload_rpc, c.reload_rpc);
  MIRAGE_APPLY(m, drain_timeout_s, c.drain_timeout_s);
  if (absl::Status s = c.Validate(); !s.ok()) return proto_convert::ConfigError(name, s.message());
  return c;
}

absl::StatusOr<ServerSettings> LoadServerConfig(const std::string& path) {
  if (path.empty()) return ParseServerConfig("", "built-in defaults");
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseServerConfig(*text, path);
}

}  // namespace mirage::server
