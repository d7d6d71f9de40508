#include "robot_bridge/bridge_app.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/sim/barn_paths.h"
#include "core/sim/episode.h"
#include "logging/logging.h"
#ifdef MIRAGE_HAVE_ROS
#include "robot_bridge/ros/ros_robot.h"
#endif
#ifdef MIRAGE_HAVE_ROS2
#include "robot_bridge/ros2/ros2_robot.h"
#endif

namespace mirage::robot_bridge {
namespace {

// The robots this build drives, for the error that names an unknown one.
constexpr const char* kBuiltInRobots =
    "sim"
#ifdef MIRAGE_HAVE_ROS
    ", ros"
#endif
#ifdef MIRAGE_HAVE_ROS2
    ", ros2"
#endif
    ;

bool RobotIsBuiltIn(const std::string& robot) {
#ifdef MIRAGE_HAVE_ROS
  if (robot == "ros") return true;
#endif
#ifdef MIRAGE_HAVE_ROS2
  if (robot == "ros2") return true;
#endif
  return robot == "sim";
}

#ifdef MIRAGE_HAVE_ROS2
Ros2RobotOptions Ros2Options(const BridgeSettings::Ros2& r) {
  Ros2RobotOptions o;
  o.ns = r.ns;
  o.scan_topic = r.scan_topic;
  o.odom_topic = r.odom_topic;
  o.goal_topic = r.goal_topic;
  o.cmd_vel_topic = r.cmd_vel_topic;
  o.goal_reached_topic = r.goal_reached_topic;
  o.cmd_vel_stamped = r.cmd_vel_stamped;
  o.cmd_vel_frame = r.cmd_vel_frame;
  o.odom_frame = r.odom_frame;
  o.laser_mount = r.laser_mount;
  o.domain_id = r.domain_id;
  return o;
}
#endif

// The flags over the config's values: each flag that was given replaces its field.
void ApplyFlags(const BridgeAppOptions& o, BridgeSettings* s) {
  if (!o.world.empty()) s->sim.world = o.world;
  if (!o.policy.empty()) s->loop.policy = o.policy;
  if (!o.servers.empty()) s->link.servers = o.servers;
  if (o.stream) s->link.stream = true;
  if (o.real_time) s->sim.real_time = true;
  if (!o.sim_model.sim.empty()) s->sim.model.sim = o.sim_model.sim;
  if (!o.sim_model.outline.empty()) s->sim.model.outline = o.sim_model.outline;
  if (!o.sim_model.physics_config.empty()) {
    s->sim.model.physics_config = o.sim_model.physics_config;
  }
  if (!o.log_level.empty()) s->log_level = o.log_level;
}

// --link-mode over the config's link.mode, the --link-* network flags over sim.network.
absl::Status ApplyLinkFlags(const BridgeAppOptions& o, BridgeSettings* s) {
  if (!o.link_mode.empty()) {
    if (absl::Status st = ParseLinkMode(o.link_mode, &s->loop.link_mode); !st.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("--link-mode: ", st.message()));
    }
  }
  if (!o.network.given) return absl::OkStatus();
  if (o.robot != "sim") {
    return absl::InvalidArgumentError(
        "--link-delay-ms, --link-jitter-ms, --link-jitter, --link-loss, --link-stream and "
        "--link-retransmit-ms simulate a network for the simulated robot (--robot sim)");
  }
  const BridgeAppOptions::Network& f = o.network;
  absl::StatusOr<sim::LinkConfig> n = sim::LinkFromMilliseconds(f.delay_ms, f.jitter_ms, f.jitter,
                                                                f.loss, f.stream, f.retransmit_ms);
  if (!n.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--link-jitter: ", n.status().message()));
  }
  if (absl::Status st = n->Validate(); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--link-*: ", st.message()));
  }
  s->sim.network = *n;
  return absl::OkStatus();
}

}  // namespace

BridgeApp::BridgeApp(BridgeSettings settings, const BridgeAppOptions& options)
    : settings_(std::move(settings)), options_(options) {}

BridgeApp::~BridgeApp() = default;

absl::StatusOr<std::unique_ptr<BridgeApp>> BridgeApp::Create(const BridgeAppOptions& options) {
  absl::StatusOr<BridgeSettings> s = LoadBridgeConfig(options.config_path);
  if (!s.ok()) return s.status();
  ApplyFlags(options, &*s);
  if (absl::Status f = ApplyLinkFlags(options, &*s); !f.ok()) return f;
  if (absl::Status v = s->Validate(); !v.ok()) return v;
  if (!RobotIsBuiltIn(options.robot)) {
    return absl::InvalidArgumentError(
        absl::StrCat("robot '", options.robot, "' is not built in (", kBuiltInRobots, ")"));
  }
  if (absl::Status l = logging::Setup(
          s->log_level, s->log_json ? logging::Format::kJson : logging::Format::kText);
      !l.ok()) {
    return l;
  }
#ifdef MIRAGE_HAVE_ROS2
  // The names are checked here, with the other settings, before anything is started.
  if (options.robot == "ros2") {
    if (absl::Status r = Ros2Options(s->ros2).Validate(); !r.ok()) return r;
  }
#endif
  std::unique_ptr<BridgeApp> app(new BridgeApp(*std::move(s), options));
  if (options.robot == "sim") {
    if (absl::Status st = app->PrepareSim(); !st.ok()) return st;
  }
  // The channels are made here (no connection yet: gRPC connects lazily), so that a bad
  // address is refused with the other settings.
  absl::StatusOr<std::unique_ptr<PlannerLink>> link = PlannerLink::Create(app->settings_.link);
  if (!link.ok()) return link.status();
  app->link_ = *std::move(link);
  const BridgeSettings& st = app->settings_;
  if (options.robot == "sim" && st.sim.UsesNetwork(st.loop)) {
    // Simulation time stands still while the server answers: the robot waits for it.
    const double wait_s = st.loop.request_timeout_s > 0.0 ? st.loop.request_timeout_s : 10.0;
    app->network_ = std::make_unique<SimulatedNetwork>(st.sim.network, st.sim.network, st.sim.seed,
                                                       app->link_.get(), wait_s);
    return app;
  }
  // The new link: one request pool of max_in_flight links of their own (each its channels).
  if (app->settings_.loop.link_mode != LinkMode::kSync) {
    const PlannerLinkOptions link_options = app->settings_.link;
    absl::StatusOr<std::unique_ptr<AsyncPlanner>> async =
        AsyncPlanner::Create([link_options] { return PlannerLink::Create(link_options); },
                             app->settings_.loop.horizon.max_in_flight);
    if (!async.ok()) return async.status();
    app->async_ = *std::move(async);
  }
  return app;
}

absl::Status BridgeApp::PrepareSim() {
  const BridgeSettings::Sim& sim = settings_.sim;
  absl::StatusOr<std::string> resolved = sim::ResolveBarnWorld(sim.world);
  if (!resolved.ok()) return resolved.status();
  world_path_ = *resolved;
  const std::string walls = sim.walls.empty() ? sim::WallsBeside(world_path_) : sim.walls;
  SimRobotOptions options;
  options.episode.seed = sim.seed;
  options.episode.control_period = settings_.loop.period();
  options.real_time = sim.real_time;
  if (absl::Status st = proto_convert::ApplySimModel(sim.model, &options.episode); !st.ok()) {
    return st;
  }
  // The wall clock of a real-time run starts at the loop's first cycle, not here.
  absl::StatusOr<std::unique_ptr<SimRobot>> robot =
      SimRobot::FromWorldFile(world_path_, walls, options);
  if (!robot.ok()) return robot.status();
  sim_robot_ = *std::move(robot);
  robot_ = sim_robot_.get();
  return absl::OkStatus();
}

// Before the robot is driven: the connections to the servers, so that the first cycle does not
// pay for the handshakes. Unreachable servers are the control loop's to handle (it stops the
// robot and retries), so the bridge starts anyway.
void BridgeApp::WaitForServers() {
  const PlannerLinkOptions& options = settings_.link;
  if (options.connect_timeout_s <= 0.0) return;
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::microseconds(static_cast<int64_t>(options.connect_timeout_s * 1e6));
  int connected = link_->WaitForConnected(deadline);
  if (async_ != nullptr) connected = std::min(connected, async_->WaitForConnected(deadline));
  const int total = static_cast<int>(options.servers.size());
  if (connected == total) {
    logging::Debug("connected to the planning servers", {{"servers", total}});
  } else {
    logging::Warn(
        "not every planning server is reachable yet",
        {{"connected", connected}, {"servers", total}, {"waited_s", options.connect_timeout_s}});
  }
}

absl::Status BridgeApp::ConnectRos() {
#ifdef MIRAGE_HAVE_ROS
  const BridgeSettings::Ros& ros = settings_.ros;
  RosRobotOptions options;
  options.scan_topic = ros.scan_topic;
  options.odom_topic = ros.odom_topic;
  options.goal_topic = ros.goal_topic;
  options.cmd_vel_topic = ros.cmd_vel_topic;
  options.goal_reached_topic = ros.goal_reached_topic;
  options.odom_frame = ros.odom_frame;
  options.laser_mount = ros.laser_mount;
  options.sigint_handler = false;  // SIGINT/SIGTERM are the process's: they call Stop()
  absl::StatusOr<std::unique_ptr<RosRobot>> robot = RosRobot::Create(options, "mirage_bridge");
  if (!robot.ok()) return robot.status();
  ros_robot_ = *std::move(robot);
  robot_ = ros_robot_.get();
  return absl::OkStatus();
#else
  return absl::FailedPreconditionError("this build has no ROS backend");
#endif
}

absl::Status BridgeApp::ConnectRos2() {
#ifdef MIRAGE_HAVE_ROS2
  absl::StatusOr<std::unique_ptr<Ros2Robot>> robot = Ros2Robot::Create(Ros2Options(settings_.ros2));
  if (!robot.ok()) return robot.status();
  ros_robot_ = *std::move(robot);
  robot_ = ros_robot_.get();
  return absl::OkStatus();
#else
  return absl::FailedPreconditionError("this build has no ROS 2 backend");
#endif
}

absl::Status BridgeApp::Start() {
  WaitForServers();
  if (options_.robot == "ros") {
    if (absl::Status st = ConnectRos(); !st.ok()) return st;
  }
  if (options_.robot == "ros2") {
    if (absl::Status st = ConnectRos2(); !st.ok()) return st;
  }
  loop_ = std::make_unique<ControlLoop>(settings_.loop, robot_, link_.get(), async_.get(),
                                        network_.get());
  logging::Debug("planner link", {{"mode", LinkModeName(settings_.loop.link_mode)},
                                  {"horizon_steps", settings_.loop.horizon.horizon_steps},
                                  {"max_in_flight", settings_.loop.horizon.max_in_flight}});
  return absl::OkStatus();
}

absl::Status BridgeApp::Run() {
  if (sim_robot_ != nullptr) {
    logging::Info("driving the simulated robot",
                  {{"world", world_path_},
                   {"policy", settings_.loop.policy},
                   {"sim", proto_convert::DescribeSimModel(settings_.sim.model)},
                   {"real_time", settings_.sim.real_time},
                   {"network", network_ != nullptr ? DescribeNetwork(settings_.sim.network)
                                                   : std::string("none")}});
  } else {
    logging::Info("driving the robot",
                  {{"robot", robot_->Name()}, {"policy", settings_.loop.policy}});
  }
  if (absl::Status st = loop_->Run(stop_); !st.ok()) return st;
  exit_code_ = 0;
  return sim_robot_ != nullptr ? ReportSim() : absl::OkStatus();
}

void BridgeApp::Stop() {
  stop_ = true;
  if (sim_robot_ != nullptr) sim_robot_->RequestStop();
}

absl::Status BridgeApp::ReportSim() {
  const sim::EpisodeResult& r = sim_robot_->result();
  const LoopStats& stats = loop_->stats();
  const char* outcome = r.success ? "reached the goal" : r.collision ? "collided" : "timed out";
  std::printf("%s: %s in %.2f s (BARN time), score %.4f (4-8 clip: %.4f)\n",
              std::filesystem::path(world_path_).filename().c_str(), outcome, r.time, r.score,
              r.score_4_8);
  std::printf("  policy %s via %s; %lld cycles, %lld driving, %lld stopped (%lld stops%s%s)\n",
              settings_.loop.policy.c_str(), absl::StrJoin(settings_.link.servers, ", ").c_str(),
              static_cast<long long>(stats.cycles), static_cast<long long>(stats.driving),
              static_cast<long long>(stats.stopped), static_cast<long long>(stats.stop_events),
              stats.first_stop_reason.empty() ? "" : "; first: ", stats.first_stop_reason.c_str());
  std::printf("  simulated robot: %s\n",
              proto_convert::DescribeSimModel(settings_.sim.model).c_str());
  std::printf("  requests: p50 %.2f ms, p99 %.2f ms round trip\n", loop_->RequestMsPercentile(50),
              loop_->RequestMsPercentile(99));
  if (network_ != nullptr) {
    const NetworkStats& n = network_->stats();
    std::printf("  simulated network (%s link): %s; %lld requests, %lld lost, %lld late\n",
                LinkModeName(settings_.loop.link_mode),
                DescribeNetwork(settings_.sim.network).c_str(), static_cast<long long>(n.requests),
                static_cast<long long>(n.lost), static_cast<long long>(n.late));
  }
  if (!options_.trajectory_out.empty()) {
    if (absl::Status st = sim::WriteTrajectoryCsv(options_.trajectory_out, r.trajectory);
        !st.ok()) {
      return st;
    }
    std::printf("  trajectory: %s\n", options_.trajectory_out.c_str());
  }
  exit_code_ = r.success ? 0 : 3;
  return absl::OkStatus();
}

}  // namespace mirage::robot_bridge
