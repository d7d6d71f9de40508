#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/version.h"
#include "logging/logging.h"
#include "server/metrics/metrics_interceptor.h"
#include "server/transport.h"

namespace mirage::server {
namespace {

// What mirage_model_info reports for 'registry'.
std::vector<metrics::ModelInfo> ModelInfos(const PolicyRegistry& registry) {
  std::vector<metrics::ModelInfo> models;
  for (const auto& [name, planner] : registry.planners()) {
    models.push_back({name, planner->info().kind, planner->info().version});
  }
  return models;
}

// A failure before logging is set up goes to stderr.
absl::Status Unlogged(absl::Status status) {
  std::fprintf(stderr, "mirage-server: %s\n", std::string(status.message()).c_str());
  return absl::InvalidArgumentError(status.message());
}

}  // namespace

absl::StatusOr<ServerSettings> LoadSettings(const ServerOptions& options) {
  absl::StatusOr<ServerSettings> s = LoadServerConfig(options.config_path);
  if (!s.ok()) return s;
  if (!options.address.empty()) s->address = options.address;
  if (!options.models_dir.empty()) s->models_dir = options.models_dir;
  if (!options.log_level.empty()) s->log_level = options.log_level;
  if (absl::Status v = s->Validate(); !v.ok()) return v;
  return s;
}

absl::StatusOr<std::unique_ptr<Server>> Server::Start(const ServerOptions& options) {
  std::unique_ptr<Server> server(new Server(options));
  if (absl::Status s = server->LoadModels(); !s.ok()) return s;
  server->BuildService();
  if (absl::Status s = server->StartGrpc(); !s.ok()) return s;
  if (absl::Status s = server->StartMetrics(); !s.ok()) {
    server->grpc_server_->Shutdown();
    server->shut_down_ = true;
    return s;
  }
  server->Announce();
  return server;
}

// The settings, logging and the models: everything that can fail before a socket is opened.
absl::Status Server::LoadModels() {
  absl::StatusOr<ServerSettings> settings = LoadSettings(options_);
  if (!settings.ok()) return Unlogged(settings.status());
  settings_ = *std::move(settings);
  if (absl::Status s = logging::Setup(settings_.log_level,
                                      settings_.log_format == ServerSettings::LogFormat::kJson
                                          ? logging::Format::kJson
                                          : logging::Format::kText);
      !s.ok()) {
    return Unlogged(s);
  }
  absl::StatusOr<std::shared_ptr<const PolicyRegistry>> registry =
      PolicyRegistry::Load(settings_.models_dir, settings_.planner);
  if (!registry.ok()) {
    logging::Error("cannot load models", {{"error", std::string(registry.status().message())}});
    return absl::FailedPreconditionError(registry.status().message());
  }
  initial_registry_ = *std::move(registry);
  return absl::OkStatus();
}

// The planner service with its limits, the metric families, and the reloader that re-reads the
// config (with the same overrides) and swaps the models in.
void Server::BuildService() {
  service_ = std::make_unique<PlannerService>(std::move(initial_registry_));
  HallucinateLimits hallucinate_limits;
  hallucinate_limits.max_response_bytes = static_cast<size_t>(settings_.limits.max_message_bytes);
  hallucinate_limits.max_configurations = settings_.limits.max_hallucinate_configurations;
  hallucinate_limits.max_samples = settings_.limits.max_hallucinate_samples;
  service_->SetHallucinateLimits(hallucinate_limits);
  service_->SetMaxConcurrentHallucinate(settings_.limits.max_concurrent_hallucinate);
  service_->SetMaxStreams(settings_.limits.max_streams);

  server_metrics_ =
      std::make_unique<metrics::ServerMetrics>(&metrics_registry_, mirage::kMirageVersion);
  server_metrics_->SetModels(ModelInfos(*service_->registry()));

  const ServerOptions reload_options = options_;
  metrics::ServerMetrics* server_metrics = server_metrics_.get();
  reloader_ = std::make_unique<ModelReloader>(
      [reload_options]() -> absl::StatusOr<std::shared_ptr<const PolicyRegistry>> {
        absl::StatusOr<ServerSettings> s = LoadSettings(reload_options);
        if (!s.ok()) return s.status();
        return PolicyRegistry::Load(s->models_dir, s->planner);
      },
      service_.get(),
      [server_metrics](bool ok, const PolicyRegistry& now) {
        server_metrics->RecordReload(ok);
        if (ok) server_metrics->SetModels(ModelInfos(now));
      });
  admin_ = std::make_unique<AdminService>(reloader_.get());
}

// The gRPC server: TLS, the transport limits and resource quota, the services, the metrics
// interceptor; health reports SERVING once it listens.
absl::Status Server::StartGrpc() {
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      MakeServerCredentials(settings_.tls);
  if (!credentials.ok()) {
    logging::Error("cannot set up TLS", {{"error", std::string(credentials.status().message())}});
    return absl::InvalidArgumentError(credentials.status().message());
  }
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(settings_.address, *credentials, &port_);
  ApplyTransportSettings(settings_, &builder);
  builder.RegisterService(service_.get());
  if (!settings_.metrics_address.empty()) {
    // Every RPC is counted and timed (health and reflection too) by the interceptor.
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
    creators.push_back(metrics::MakeMetricsInterceptorFactory(server_metrics_.get()));
    builder.experimental().SetInterceptorCreators(std::move(creators));
  }
  if (settings_.reload_rpc) builder.RegisterService(admin_.get());
  grpc_server_ = builder.BuildAndStart();
  if (grpc_server_ == nullptr || port_ == 0) {
    logging::Error("cannot listen", {{"address", settings_.address}});
    grpc_server_.reset();
    return absl::UnavailableError(absl::StrCat("cannot listen on ", settings_.address));
  }
  health_ = grpc_server_->GetHealthCheckService();
  reloader_->AttachHealth(health_);
  reloader_->ReportServing();
  return absl::OkStatus();
}

// The Prometheus endpoint, when metrics.address is set.
absl::Status Server::StartMetrics() {
  if (settings_.metrics_address.empty()) return absl::OkStatus();
  metrics::HttpEndpointOptions options;
  if (!metrics::HttpEndpoint::ParseAddress(settings_.metrics_address, &options)) {
    logging::Error("metrics.address is not host:port", {{"address", settings_.metrics_address}});
    return absl::InvalidArgumentError(
        absl::StrCat("metrics.address is not host:port: ", settings_.metrics_address));
  }
  options.healthy = [this] { return !stopping_.load(); };
  absl::StatusOr<std::unique_ptr<metrics::HttpEndpoint>> endpoint =
      metrics::HttpEndpoint::Start(options, &metrics_registry_);
  if (!endpoint.ok()) {
    logging::Error("cannot serve metrics", {{"error", std::string(endpoint.status().message())}});
    return absl::UnavailableError(endpoint.status().message());
  }
  metrics_endpoint_ = *std::move(endpoint);
  return absl::OkStatus();
}

// stdout: the "listening on" line first (scripts read the port from it), then the metrics
// address when there is one; then the "serving" log line.
void Server::Announce() const {
  const std::shared_ptr<const PolicyRegistry> registry = service_->registry();
  const std::string host = settings_.address.substr(0, settings_.address.rfind(':'));
  std::printf("mirage-server %s: %zu policies; listening on %s:%d\n", mirage::kMirageVersion,
              registry->Names().size(), host.c_str(), port_);
  if (metrics_endpoint_ != nullptr) {
    const std::string metrics_host =
        settings_.metrics_address.substr(0, settings_.metrics_address.rfind(':'));
    std::printf("mirage-server: metrics on http://%s:%d/metrics\n", metrics_host.c_str(),
                metrics_endpoint_->port());
  }
  std::fflush(stdout);
  logging::Info(
      "serving",
      {{"address", absl::StrCat(host, ":", port_)},
       {"policies", static_cast<int64_t>(registry->Names().size())},
       {"tls", settings_.tls.enabled() ? (settings_.tls.mutual() ? "mutual" : "server") : "off"},
       {"models", settings_.models_dir},
       {"memory_quota_bytes", settings_.limits.memory_quota_bytes},
       {"max_threads", static_cast<int64_t>(settings_.limits.max_threads)},
       {"version", mirage::kMirageVersion}});
}

Server::~Server() {
  if (grpc_server_ != nullptr && !shut_down_) {
    grpc_server_->Shutdown(std::chrono::system_clock::now());
    shut_down_ = true;
  }
  if (grpc_server_ != nullptr) Wait();
  if (metrics_endpoint_ != nullptr) metrics_endpoint_->Stop();
}

int Server::metrics_port() const {
  return metrics_endpoint_ != nullptr ? metrics_endpoint_->port() : 0;
}

absl::Status Server::ReloadModels() { return reloader_->Reload().status(); }

void Server::Drain(absl::Duration grace) {
  stopping_ = true;
  health_->Shutdown();  // every service NOT_SERVING from here on
  service_->BeginDrain();
  // Calls in flight get the drain time; gRPC's own Shutdown(deadline) would also wait for idle
  // connections to close, so the server waits for its calls and then shuts down.
  const auto deadline = std::chrono::steady_clock::now() + absl::ToChronoNanoseconds(grace);
  while (service_->in_flight() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  logging::Info("shutting down", {{"calls_cancelled", service_->in_flight()}});
  grpc_server_->Shutdown(std::chrono::system_clock::now());
  shut_down_ = true;
}

void Server::Wait() {
  if (waited_) return;
  grpc_server_->Wait();
  waited_ = true;
  if (metrics_endpoint_ != nullptr) metrics_endpoint_->Stop();
}

}  // namespace mirage::server
