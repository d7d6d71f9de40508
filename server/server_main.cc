// `mirage-server`: serves the planners of a models directory (and DWA) over gRPC.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/common/version.h"
#include "logging/logging.h"
#include "server/server.h"

namespace {

namespace server = mirage::server;
namespace logging = mirage::logging;

// The exit status for a failed start: 2 for a bad configuration, 1 for the rest.
int StartFailureExitCode(const absl::Status& status) {
  return absl::IsInvalidArgument(status) ? 2 : 1;
}

// Takes 'signals' until one asks to stop (SIGINT, SIGTERM), reloading the models on each
// SIGHUP (the outcome is logged; a failure keeps the old models); returns that signal.
int WaitForStopSignal(const sigset_t& signals, server::Server* server) {
  for (;;) {
    int sig = 0;
    sigwait(&signals, &sig);
    if (sig != SIGHUP) return sig;
    (void)server->ReloadModels();
  }
}

int Run(const server::ServerOptions& options, const sigset_t& signals) {
  absl::StatusOr<std::unique_ptr<server::Server>> started = server::Server::Start(options);
  if (!started.ok()) return StartFailureExitCode(started.status());
  server::Server& s = **started;
  const int sig = WaitForStopSignal(signals, &s);
  logging::Info("draining", {{"signal", sig}, {"timeout_s", s.settings().drain_timeout_s}});
  s.Drain(absl::Seconds(s.settings().drain_timeout_s));
  s.Wait();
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
  server::ServerOptions options;
  app.add_option("--config", options.config_path,
                 "Server config (mirage.config.v1.ServerConfig text-proto; see "
                 "config/server.textproto)")
      ->check(CLI::ExistingFile);
  app.add_option("--address", options.address,
                 "host:port to listen on, port 0: any free port (overrides the config; "
                 "default 127.0.0.1:50051)");
  app.add_option("--models", options.models_dir,
                 "Folder of *.model files (overrides the config; default models)");
  app.add_option("--log-level", options.log_level,
                 "trace, debug, info, warn, error or off (overrides the config; default info)");
  app.set_version_flag("--version", std::string("mirage-server ") + mirage::kMirageVersion);
  CLI11_PARSE(app, argc, argv);

  // Signals are taken by this thread (sigwait in Run), not by async handlers: blocked here,
  // before any thread starts, so every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return Run(options, signals);
}
