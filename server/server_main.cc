// `mirage-server`: serves the planners of a models directory (and DWA) over gRPC.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/version.h"
#include "logging/logging.h"
#include "server/admin_service.h"
#include "server/metrics/http_endpoint.h"
#include "server/metrics/metrics_interceptor.h"
#include "server/metrics/server_metrics.h"
#include "server/model_reloader.h"
#include "server/planner_service.h"
#include "server/server_config.h"
#include "server/transport.h"

namespace {

namespace server = mirage::server;
namespace logging = mirage::logging;
namespace metrics = mirage::server::metrics;

struct Flags {
  std::string config_path;
  std::string address;
  std::string models;
  std::string log_level;
};

// The config file with the flags on top.
absl::StatusOr<server::ServerSettings> LoadSettings(const Flags& flags) {
  absl::StatusOr<server::ServerSettings> s = server::LoadServerConfig(flags.config_path);
  if (!s.ok()) return s;
  if (!flags.address.empty()) s->address = flags.address;
  if (!flags.models.empty()) s->models_dir = flags.models;
  if (!flags.log_level.empty()) s->log_level = flags.log_level;
  if (absl::Status v = s->Validate(); !v.ok()) return v;
  return s;
}

// What mirage_model_info reports for 'registry'.
std::vector<metrics::ModelInfo> ModelInfos(const server::PolicyRegistry& registry) {
  std::vector<metrics::ModelInfo> models;
  for (const auto& [name, planner] : registry.planners()) {
    models.push_back({name, planner->info().kind, planner->info().version});
  }
  return models;
}

int Run(const Flags& flags) {
  absl::StatusOr<server::ServerSettings> settings = LoadSettings(flags);
  if (!settings.ok()) {
    std::fprintf(stderr, "mirage-server: %s\n", std::string(settings.status().message()).c_str());
    return 2;
  }
  if (absl::Status s = logging::Setup(
          settings->log_level, settings->log_format == server::ServerSettings::LogFormat::kJson
                                   ? logging::Format::kJson
                                   : logging::Format::kText);
      !s.ok()) {
    std::fprintf(stderr, "mirage-server: %s\n", std::string(s.message()).c_str());
    return 2;
  }
  absl::StatusOr<std::shared_ptr<const server::PolicyRegistry>> registry =
      server::PolicyRegistry::Load(settings->models_dir, settings->planner);
  if (!registry.ok()) {
    logging::Error("cannot load models", {{"error", std::string(registry.status().message())}});
    return 1;
  }
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      server::MakeServerCredentials(settings->tls);
  if (!credentials.ok()) {
    logging::Error("cannot set up TLS", {{"error", std::string(credentials.status().message())}});
    return 2;
  }
  server::PlannerService service(*registry);
  server::HallucinateLimits hallucinate_limits;
  hallucinate_limits.max_response_bytes = static_cast<size_t>(settings->limits.max_message_bytes);
  hallucinate_limits.max_configurations = settings->limits.max_hallucinate_configurations;
  hallucinate_limits.max_samples = settings->limits.max_hallucinate_samples;
  service.SetHallucinateLimits(hallucinate_limits);
  service.SetMaxConcurrentHallucinate(settings->limits.max_concurrent_hallucinate);
  service.SetMaxStreams(settings->limits.max_streams);

  metrics::MetricsRegistry metrics_registry;
  metrics::ServerMetrics server_metrics(&metrics_registry, mirage::kMirageVersion);
  server_metrics.SetModels(ModelInfos(**registry));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(settings->address, *credentials, &port);
  server::ApplyTransportSettings(*settings, &builder);
  builder.RegisterService(&service);
  if (!settings->metrics_address.empty()) {
    // Every RPC is counted and timed (health and reflection too) by the interceptor.
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
    creators.push_back(metrics::MakeMetricsInterceptorFactory(&server_metrics));
    builder.experimental().SetInterceptorCreators(std::move(creators));
  }
  const Flags reload_flags = flags;
  server::ModelReloader reloader(
      [reload_flags]() -> absl::StatusOr<std::shared_ptr<const server::PolicyRegistry>> {
        absl::StatusOr<server::ServerSettings> s = LoadSettings(reload_flags);
        if (!s.ok()) return s.status();
        return server::PolicyRegistry::Load(s->models_dir, s->planner);
      },
      &service,
      [&server_metrics](bool ok, const server::PolicyRegistry& now) {
        server_metrics.RecordReload(ok);
        if (ok) server_metrics.SetModels(ModelInfos(now));
      });
  server::AdminService admin(&reloader);
  if (settings->reload_rpc) builder.RegisterService(&admin);
  std::unique_ptr<grpc::Server> grpc_server = builder.BuildAndStart();
  if (grpc_server == nullptr || port == 0) {
    logging::Error("cannot listen", {{"address", settings->address}});
    return 1;
  }
  grpc::HealthCheckServiceInterface* health = grpc_server->GetHealthCheckService();
  reloader.AttachHealth(health);
  reloader.ReportServing();

  std::atomic<bool> stopping{false};
  std::unique_ptr<metrics::HttpEndpoint> metrics_endpoint;
  if (!settings->metrics_address.empty()) {
    metrics::HttpEndpointOptions options;
    if (!metrics::HttpEndpoint::ParseAddress(settings->metrics_address, &options)) {
      logging::Error("metrics.address is not host:port", {{"address", settings->metrics_address}});
      grpc_server->Shutdown();
      return 2;
    }
    options.healthy = [&stopping] { return !stopping.load(); };
    absl::StatusOr<std::unique_ptr<metrics::HttpEndpoint>> endpoint =
        metrics::HttpEndpoint::Start(options, &metrics_registry);
    if (!endpoint.ok()) {
      logging::Error("cannot serve metrics", {{"error", std::string(endpoint.status().message())}});
      grpc_server->Shutdown();
      return 1;
    }
    metrics_endpoint = *std::move(endpoint);
  }

  // stdout: the "listening on" line first (scripts read the port from it), then the metrics
  // address when there is one.
  const std::string host = settings->address.substr(0, settings->address.rfind(':'));
  std::printf("mirage-server %s: %zu policies; listening on %s:%d\n", mirage::kMirageVersion,
              (*registry)->Names().size(), host.c_str(), port);
  if (metrics_endpoint != nullptr) {
    const std::string metrics_host =
        settings->metrics_address.substr(0, settings->metrics_address.rfind(':'));
    std::printf("mirage-server: metrics on http://%s:%d/metrics\n", metrics_host.c_str(),
                metrics_endpoint->port());
  }
  std::fflush(stdout);
  logging::Info(
      "serving",
      {{"address", absl::StrCat(host, ":", port)},
       {"policies", static_cast<int64_t>((*registry)->Names().size())},
       {"tls", settings->tls.enabled() ? (settings->tls.mutual() ? "mutual" : "server") : "off"},
       {"models", settings->models_dir},
       {"memory_quota_bytes", settings->limits.memory_quota_bytes},
       {"max_threads", static_cast<int64_t>(settings->limits.max_threads)},
       {"version", mirage::kMirageVersion}});

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  std::thread waiter([&] {
    for (;;) {
      int sig = 0;
      sigwait(&signals, &sig);
      if (sig == SIGHUP) {
        (void)reloader.Reload();  // the outcome is logged; a failure keeps the old models
        continue;
      }
      logging::Info("draining", {{"signal", sig}, {"timeout_s", settings->drain_timeout_s}});
      stopping = true;
      health->Shutdown();  // every service NOT_SERVING from here on
      service.BeginDrain();
      // Calls in flight get the drain time; gRPC's own Shutdown(deadline) would also wait for
      // idle connections to close, so the server waits for its calls and then shuts down.
      const auto deadline =
          std::chrono::steady_clock::now() +
          std::chrono::microseconds(static_cast<int64_t>(settings->drain_timeout_s * 1e6));
      while (service.in_flight() > 0 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      logging::Info("shutting down", {{"calls_cancelled", service.in_flight()}});
      grpc_server->Shutdown(std::chrono::system_clock::now());
      return;
    }
  });
  grpc_server->Wait();
  waiter.join();
  if (metrics_endpoint != nullptr) metrics_endpoint->Stop();
  logging::Info("stopped");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mirage-server - the Mirage planning service (mirage.v1.Planner over gRPC).\n"
      "Serves every model of the models directory (LfH with its deployment pipeline; HLSD sober\n"
      "and as NAME-safety) and the DWA baseline, with grpc.health.v1, server reflection and\n"
      "mirage.v1.Admin. Prints 'listening on HOST:PORT' on stdout once it serves; logs go to\n"
      "stderr. SIGHUP reloads the models; SIGINT/SIGTERM drain and exit."};
  Flags flags;
  app.add_option("--config", flags.config_path,
                 "Server config (mirage.config.v1.ServerConfig text-proto; see "
                 "config/server.textproto)")
      ->check(CLI::ExistingFile);
  app.add_option("--address", flags.address,
                 "host:port to listen on, port 0: any free port (overrides the config; "
                 "default 127.0.0.1:50051)");
  app.add_option("--models", flags.models,
                 "Folder of *.model files (overrides the config; default models)");
  app.add_option("--log-level", flags.log_level,
                 "trace, debug, info, warn, error or off (overrides the config; default info)");
  app.set_version_flag("--version", std::string("mirage-server ") + mirage::kMirageVersion);
  CLI11_PARSE(app, argc, argv);

  // Signals are taken by a thread of our own (sigwait), not by async handlers: blocked here,
  // before any thread starts, so every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return Run(flags);
}
