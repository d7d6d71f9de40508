// `mirage-bridge`: drives a robot (the built-in simulator by default, ROS 1 or ROS 2 topics) with
// commands from one or more planning servers. Parses the flags and runs a BridgeApp.
#include <pthread.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "core/common/version.h"
#include "proto/convert/sim_model_flags.h"
#include "robot_bridge/bridge_app.h"

namespace {

namespace robot_bridge = mirage::robot_bridge;

int Fail(const absl::Status& status, int exit_code) {
  std::fprintf(stderr, "mirage-bridge: %s\n", std::string(status.message()).c_str());
  return exit_code;
}

void AddFlags(CLI::App* app, robot_bridge::BridgeAppOptions* o) {
  app->add_option("--config", o->config_path,
                  "Bridge config (mirage.config.v1.BridgeConfig; see config/bridge.textproto)")
      ->check(CLI::ExistingFile);
  app->add_option("--robot", o->robot,
                  "sim (the built-in simulator), ros (ROS 1 topics) or ros2 (ROS 2 topics on DDS;\n"
                  "the domain from ros2.domain_id, else $ROS_DOMAIN_ID)")
      ->capture_default_str();
  app->add_option(
      "--world", o->world,
      "Simulator: a BARN world number (of data/barn, or $MIRAGE_BARN_DIR) or a world file");
  app->add_option("--policy,-p", o->policy, "Server policy (default lfh-1.0)");
  app->add_option("--server,-s", o->servers,
                  "host:port of a planning server; several (repeat, or comma-separated) for\n"
                  "round-robin and failover (default 127.0.0.1:50051)")
      ->delimiter(',');
  app->add_flag("--stream", o->stream, "One PlanStream session per server instead of unary");
  app->add_flag("--real-time", o->real_time, "Simulator: pace with the wall clock");
  mirage::proto_convert::AddSimModelOptions(app, &o->sim_model);  // the simulator's robot
  app->add_option("--trajectory", o->trajectory_out,
                  "Simulator: write the trajectory CSV (t,x,y,yaw); draw it with\n"
                  "`mirage render --trajectory FILE --world N -o PICTURE`");
  app->add_option("--log-level", o->log_level, "trace, debug, info, warn, error or off");
  app->add_option("--link-mode", o->link_mode,
                  "sync (each answer within the deadline, else a stop), predictive (pipelined "
                  "requests, command horizons, the robot's own check) or auto (default: the "
                  "config's link.mode, sync)");
  robot_bridge::BridgeAppOptions::Network* n = &o->network;
  app->add_option("--link-delay-ms", n->delay_ms,
                  "Simulator: a simulated network to the servers in simulation time (sim.network;\n"
                  "any of these --link-* flags replaces it): one-way mean delay, ms")
      ->capture_default_str();
  app->add_option("--link-jitter-ms", n->jitter_ms, "One-way delay spread, ms")
      ->capture_default_str();
  app->add_option("--link-jitter", n->jitter, "Delay distribution: normal, uniform, exponential")
      ->capture_default_str();
  app->add_option("--link-loss", n->loss, "Probability a message is lost, each way")
      ->capture_default_str();
  app->add_flag("--link-stream", n->stream,
                "In-order delivery; a loss is a retransmission after --link-retransmit-ms (TCP)");
  app->add_option("--link-retransmit-ms", n->retransmit_ms, "Retransmission timeout, ms")
      ->capture_default_str();
}

// Whether any of the simulated network's flags was given.
bool NetworkGiven(const CLI::App& app) {
  for (const char* flag : {"--link-delay-ms", "--link-jitter-ms", "--link-jitter", "--link-loss",
                           "--link-stream", "--link-retransmit-ms"}) {
    if (app.count(flag) > 0) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mirage-bridge - drives a robot with commands from Mirage planning servers.\n"
      "Every control cycle: the robot's latest scan, odometry and goal -> rolling map, global\n"
      "path, goal and progress checks -> a PlanRequest to one of the servers -> velocity and\n"
      "acceleration limits -> the motors. Stops the robot (zero velocity) whenever the server\n"
      "fails or is late, or a sensor goes quiet, and resumes when things recover.\n"
      "With the simulated robot it prints the run's outcome and exits 0 on success, 3 otherwise."};
  robot_bridge::BridgeAppOptions options;
  AddFlags(&app, &options);
  app.set_version_flag("--version", std::string("mirage-bridge ") + mirage::kMirageVersion);
  CLI11_PARSE(app, argc, argv);
  options.network.given = NetworkGiven(app);

  // SIGINT/SIGTERM stop the loop (the robot gets a zero command); a thread of ours takes them.
  // Blocked from here on, so one that comes while the bridge starts waits for that thread.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  absl::StatusOr<std::unique_ptr<robot_bridge::BridgeApp>> bridge =
      robot_bridge::BridgeApp::Create(options);
  if (!bridge.ok()) return Fail(bridge.status(), 2);
  robot_bridge::BridgeApp* b = bridge->get();
  std::thread waiter([signals, b] {
    int sig = 0;
    sigwait(&signals, &sig);
    b->Stop();
  });
  int exit_code = 0;
  if (absl::Status st = b->Start(); !st.ok()) {
    exit_code = Fail(st, 2);
  } else if (absl::Status r = b->Run(); !r.ok()) {
    exit_code = Fail(r, 1);
  } else {
    exit_code = b->exit_code();
  }
  std::fflush(stdout);
  pthread_kill(waiter.native_handle(), SIGTERM);  // wakes the waiter if no signal came
  waiter.join();
  return exit_code;
}
