// `mirage-bridge`: drives a robot (the built-in simulator by default, or ROS 1 topics) with
// commands from one or more planning servers.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/render/world_map.h"
#include "core/common/version.h"
#include "core/sim/barn_paths.h"
#include "core/sim/episode.h"
#include "logging/logging.h"
#include "proto/convert/sim_model_flags.h"
#include "robot_bridge/bridge_config.h"
#include "robot_bridge/control_loop.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/sim_robot.h"
#ifdef MIRAGE_HAVE_ROS
#include "robot_bridge/ros/ros_robot.h"
#endif

namespace {

namespace robot_bridge = mirage::robot_bridge;
namespace logging = mirage::logging;

struct Flags {
  std::string config_path;
  std::string robot = "sim";
  std::string world;
  std::string policy;
  std::vector<std::string> servers;
  bool stream = false;
  bool real_time = false;
  // --sim, --outline, --physics-config: each replaces the config's value when given.
  mirage::proto_convert::SimModelOptions sim_model{"", "", ""};
  std::string trajectory_out;
  std::string picture_out;
  std::string log_level;
};

std::atomic<bool> g_stop{false};

// Before the robot is driven: the connections to the servers, so that the first cycle does not
// pay for the handshakes. Unreachable servers are the control loop's to handle (it stops the
// robot and retries), so the bridge starts anyway.
void WaitForServers(const robot_bridge::PlannerLinkOptions& options,
                    robot_bridge::PlannerLink* link) {
  if (options.connect_timeout_s <= 0.0) return;
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::microseconds(static_cast<int64_t>(options.connect_timeout_s * 1e6));
  const int connected = link->WaitForConnected(deadline);
  const int total = static_cast<int>(options.servers.size());
  if (connected == total) {
    logging::Debug("connected to the planning servers", {{"servers", total}});
  } else {
    logging::Warn(
        "not every planning server is reachable yet",
        {{"connected", connected}, {"servers", total}, {"waited_s", options.connect_timeout_s}});
  }
}

int RunSim(const robot_bridge::BridgeSettings& s, const Flags& flags,
           robot_bridge::PlannerLink* link) {
  absl::StatusOr<std::string> resolved = mirage::sim::ResolveBarnWorld(s.sim.world);
  if (!resolved.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(resolved.status().message()).c_str());
    return 2;
  }
  const std::string& world = *resolved;
  const std::string walls = s.sim.walls.empty() ? mirage::sim::WallsBeside(world) : s.sim.walls;
  robot_bridge::SimRobotOptions options;
  options.episode.seed = s.sim.seed;
  options.episode.control_period = s.loop.period();
  options.real_time = s.sim.real_time;
  if (absl::Status st = mirage::proto_convert::ApplySimModel(s.sim.model, &options.episode);
      !st.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(st.message()).c_str());
    return 2;
  }
  absl::StatusOr<std::unique_ptr<robot_bridge::SimRobot>> robot =
      robot_bridge::SimRobot::FromWorldFile(world, walls, options);
  if (!robot.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(robot.status().message()).c_str());
    return 2;
  }
  robot_bridge::ControlLoop loop(s.loop, robot->get(), link);
  logging::Info("driving the simulated robot",
                {{"world", world},
                 {"policy", s.loop.policy},
                 {"sim", mirage::proto_convert::DescribeSimModel(s.sim.model)},
                 {"real_time", s.sim.real_time}});
  if (absl::Status st = loop.Run(g_stop); !st.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(st.message()).c_str());
    return 1;
  }
  const mirage::sim::EpisodeResult& r = (*robot)->result();
  const robot_bridge::LoopStats& stats = loop.stats();
  const char* outcome = r.success ? "reached the goal" : r.collision ? "collided" : "timed out";
  std::printf("%s: %s in %.2f s (BARN time), score %.4f (4-8 clip: %.4f)\n",
              std::filesystem::path(world).filename().c_str(), outcome, r.time, r.score,
              r.score_4_8);
  std::printf("  policy %s via %s; %lld cycles, %lld driving, %lld stopped (%lld stops%s%s)\n",
              s.loop.policy.c_str(), absl::StrJoin(s.link.servers, ", ").c_str(),
              static_cast<long long>(stats.cycles), static_cast<long long>(stats.driving),
              static_cast<long long>(stats.stopped), static_cast<long long>(stats.stop_events),
              stats.first_stop_reason.empty() ? "" : "; first: ", stats.first_stop_reason.c_str());
  std::printf("  simulated robot: %s\n",
              mirage::proto_convert::DescribeSimModel(s.sim.model).c_str());
  std::printf("  requests: p50 %.2f ms, p99 %.2f ms round trip\n", loop.RequestMsPercentile(50),
              loop.RequestMsPercentile(99));
  if (!flags.trajectory_out.empty()) {
    if (absl::Status st = mirage::sim::WriteTrajectoryCsv(flags.trajectory_out, r.trajectory);
        !st.ok()) {
      std::fprintf(stderr, "mirage-bridge: %s\n", std::string(st.message()).c_str());
      return 1;
    }
    std::printf("  trajectory: %s\n", flags.trajectory_out.c_str());
  }
  if (!flags.picture_out.empty()) {
    mirage::render::WorldMapOptions pic;
    pic.title = absl::StrFormat("%s, %s through mirage-server",
                                std::filesystem::path(world).filename().string(), s.loop.policy);
    pic.collision_outline = options.episode.collision_outline;  // the outline that was checked
    if (absl::Status st = mirage::render::RenderWorldMap(flags.picture_out, (*robot)->world(),
                                                         {{"bridge", &r}}, pic);
        !st.ok()) {
      std::fprintf(stderr, "mirage-bridge: %s\n", std::string(st.message()).c_str());
      return 1;
    }
    std::printf("  picture: %s\n", flags.picture_out.c_str());
  }
  return r.success ? 0 : 3;
}

#ifdef MIRAGE_HAVE_ROS
int RunRos(const robot_bridge::BridgeSettings& s, robot_bridge::PlannerLink* link) {
  robot_bridge::RosRobotOptions options;
  options.scan_topic = s.ros.scan_topic;
  options.odom_topic = s.ros.odom_topic;
  options.goal_topic = s.ros.goal_topic;
  options.cmd_vel_topic = s.ros.cmd_vel_topic;
  options.goal_reached_topic = s.ros.goal_reached_topic;
  options.odom_frame = s.ros.odom_frame;
  options.laser_mount = s.ros.laser_mount;
  options.sigint_handler = false;  // SIGINT/SIGTERM are ours: they stop the loop
  absl::StatusOr<std::unique_ptr<robot_bridge::RosRobot>> robot =
      robot_bridge::RosRobot::Create(options, "mirage_bridge");
  if (!robot.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(robot.status().message()).c_str());
    return 2;
  }
  robot_bridge::ControlLoop loop(s.loop, robot->get(), link);
  logging::Info("driving the ROS robot", {{"policy", s.loop.policy}});
  if (absl::Status st = loop.Run(g_stop); !st.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(st.message()).c_str());
    return 1;
  }
  return 0;
}
#endif

int Run(const Flags& flags) {
  absl::StatusOr<robot_bridge::BridgeSettings> s =
      robot_bridge::LoadBridgeConfig(flags.config_path);
  if (!s.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(s.status().message()).c_str());
    return 2;
  }
  if (!flags.world.empty()) s->sim.world = flags.world;
  if (!flags.policy.empty()) s->loop.policy = flags.policy;
  if (!flags.servers.empty()) s->link.servers = flags.servers;
  if (flags.stream) s->link.stream = true;
  if (flags.real_time) s->sim.real_time = true;
  if (!flags.sim_model.sim.empty()) s->sim.model.sim = flags.sim_model.sim;
  if (!flags.sim_model.outline.empty()) s->sim.model.outline = flags.sim_model.outline;
  if (!flags.sim_model.physics_config.empty()) {
    s->sim.model.physics_config = flags.sim_model.physics_config;
  }
  if (!flags.log_level.empty()) s->log_level = flags.log_level;
  if (absl::Status v = s->Validate(); !v.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(v.message()).c_str());
    return 2;
  }
  if (absl::Status l = logging::Setup(
          s->log_level, s->log_json ? logging::Format::kJson : logging::Format::kText);
      !l.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(l.message()).c_str());
    return 2;
  }
  absl::StatusOr<std::unique_ptr<robot_bridge::PlannerLink>> link =
      robot_bridge::PlannerLink::Create(s->link);
  if (!link.ok()) {
    std::fprintf(stderr, "mirage-bridge: %s\n", std::string(link.status().message()).c_str());
    return 2;
  }
  WaitForServers(s->link, link->get());
  if (flags.robot == "sim") return RunSim(*s, flags, link->get());
#ifdef MIRAGE_HAVE_ROS
  if (flags.robot == "ros") return RunRos(*s, link->get());
#endif
  std::fprintf(stderr, "mirage-bridge: robot '%s' is not built in (sim%s)\n", flags.robot.c_str(),
#ifdef MIRAGE_HAVE_ROS
               ", ros"
#else
               ""
#endif
  );
  return 2;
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
  Flags flags;
  app.add_option("--config", flags.config_path,
                 "Bridge config (mirage.config.v1.BridgeConfig; see config/bridge.textproto)")
      ->check(CLI::ExistingFile);
  app.add_option("--robot", flags.robot, "sim (the built-in simulator) or ros (ROS 1 topics)")
      ->capture_default_str();
  app.add_option(
      "--world", flags.world,
      "Simulator: a BARN world number (of data/barn, or $MIRAGE_BARN_DIR) or a world file");
  app.add_option("--policy,-p", flags.policy, "Server policy (default lfh-1.0)");
  app.add_option("--server,-s", flags.servers,
                 "host:port of a planning server; several (repeat, or comma-separated) for\n"
                 "round-robin and failover (default 127.0.0.1:50051)")
      ->delimiter(',');
  app.add_flag("--stream", flags.stream, "One PlanStream session per server instead of unary");
  app.add_flag("--real-time", flags.real_time, "Simulator: pace with the wall clock");
  mirage::proto_convert::AddSimModelOptions(&app, &flags.sim_model);  // the simulator's robot
  app.add_option("--trajectory", flags.trajectory_out, "Simulator: write the trajectory CSV");
  app.add_option("--picture", flags.picture_out, "Simulator: draw the run (PNG or SVG)");
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error or off");
  app.set_version_flag("--version", std::string("mirage-bridge ") + mirage::kMirageVersion);
  CLI11_PARSE(app, argc, argv);

  // SIGINT/SIGTERM stop the loop (the robot gets a zero command); a thread of ours takes them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread waiter([signals] {
    int sig = 0;
    sigwait(&signals, &sig);
    g_stop = true;
  });
  waiter.detach();
  return Run(flags);
}
