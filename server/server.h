#ifndef MIRAGE_SERVER_SERVER_H_
#define MIRAGE_SERVER_SERVER_H_

#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <atomic>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "server/admin_service.h"
#include "server/metrics/http_endpoint.h"
#include "server/metrics/metrics_registry.h"
#include "server/metrics/server_metrics.h"
#include "server/model_reloader.h"
#include "server/planner_service.h"
#include "server/server_config.h"

namespace mirage::server {

// What a Server starts from: the config file and the flags that override it. A reload reads
// the file again with the same overrides on top.
struct ServerOptions {
  std::string config_path;  // mirage.config.v1.ServerConfig text-proto; empty: the defaults
  std::string address;      // host:port (port 0: any free port); empty: the config's
  std::string models_dir;   // empty: the config's
  std::string log_level;    // empty: the config's
};

// The config file with the overrides of 'options' on top, validated (InvalidArgument).
absl::StatusOr<ServerSettings> LoadSettings(const ServerOptions& options);

// `mirage-server` in-process: the models, the PlannerService (with Admin, grpc.health.v1 and
// reflection) on a gRPC server with its resource quota and TLS, the Prometheus endpoint, and
// model reloads. Lifecycle: Start() (serving once it returns) -> any number of ReloadModels()
// -> Drain() -> Wait() -> destruction. Signals are the caller's (server_main.cc).
class Server {
 public:
  // Loads the config and sets up logging from it, loads the models, and starts serving. On
  // stdout: "mirage-server VERSION: N policies; listening on HOST:PORT", then "mirage-server:
  // metrics on http://HOST:PORT/metrics" when there is a metrics endpoint; then the "serving"
  // log line. A failure is reported (stderr or the log) and returned: InvalidArgument for a
  // bad configuration (the config, logging, TLS files, metrics.address), FailedPrecondition
  // when the models cannot be loaded, Unavailable when an address cannot be served.
  static absl::StatusOr<std::unique_ptr<Server>> Start(const ServerOptions& options);
  // Shuts the gRPC server down at once (unless Drain() did) and waits for it.
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // The gRPC port (the chosen one when the address said port 0).
  int port() const { return port_; }
  // The metrics endpoint's port; 0 when there is none.
  int metrics_port() const;
  // The settings it serves with (the config and the overrides, as at Start).
  const ServerSettings& settings() const { return settings_; }

  // Reloads the models (SIGHUP; ModelReloader::Reload): the outcome is logged, and a failure
  // (FailedPrecondition) keeps the previous models serving.
  absl::Status ReloadModels();

  // Graceful shutdown: /healthz and every health service report NOT_SERVING, each PlanStream
  // ends after its next answer, calls in flight get 'grace' to finish, then the gRPC server
  // shuts down, cancelling what is left ("shutting down" log line). Call once.
  void Drain(absl::Duration grace);
  // Blocks until the gRPC server has shut down (after Drain()), then stops the metrics endpoint.
  void Wait();

 private:
  explicit Server(const ServerOptions& options) : options_(options) {}

  // Start's steps, in order.
  absl::Status LoadModels();
  void BuildService();
  absl::Status StartGrpc();
  absl::Status StartMetrics();
  void Announce() const;

  const ServerOptions options_;
  ServerSettings settings_;
  std::shared_ptr<const PolicyRegistry> initial_registry_;  // until the service holds it
  std::unique_ptr<PlannerService> service_;
  metrics::MetricsRegistry metrics_registry_;
  std::unique_ptr<metrics::ServerMetrics> server_metrics_;
  std::unique_ptr<ModelReloader> reloader_;
  std::unique_ptr<AdminService> admin_;
  std::unique_ptr<grpc::Server> grpc_server_;            // destroyed before the services it serves
  grpc::HealthCheckServiceInterface* health_ = nullptr;  // owned by grpc_server_
  std::unique_ptr<metrics::HttpEndpoint> metrics_endpoint_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};  // Drain() began: /healthz answers 503
  bool shut_down_ = false;             // grpc_server_->Shutdown() was called
  bool waited_ = false;
};

}  // namespace mirage::server

#endif  // MIRAGE_SERVER_SERVER_H_
