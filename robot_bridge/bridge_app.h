#ifndef MIRAGE_ROBOT_BRIDGE_BRIDGE_APP_H_
#define MIRAGE_ROBOT_BRIDGE_BRIDGE_APP_H_

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "proto/convert/sim_model.h"
#include "robot_bridge/async_planner.h"
#include "robot_bridge/bridge_config.h"
#include "robot_bridge/control_loop.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/robot_backend.h"
#include "robot_bridge/sim_robot.h"
#include "robot_bridge/simulated_network.h"

namespace mirage::robot_bridge {

// What `mirage-bridge` is started with: the config file and the flags that override it. An
// empty string (or false) leaves the config's value.
struct BridgeAppOptions {
  std::string config_path;  // mirage.config.v1.BridgeConfig; empty: the defaults
  // "sim" (the built-in simulator), "ros" (ROS 1) or "ros2" (ROS 2 on DDS), the last two when
  // built.
  std::string robot = "sim";
  std::string world;
  std::string policy;
  std::vector<std::string> servers;
  bool stream = false;
  bool real_time = false;
  proto_convert::SimModelOptions sim_model{"", "", ""};  // --sim, --outline, --physics-config
  std::string trajectory_out;  // simulator: the run's trajectory CSV (t,x,y,yaw)
  std::string log_level;
  std::string link_mode;  // --link-mode: sync, predictive or auto; empty: the config's
  // --link-delay-ms, --link-jitter-ms, --link-jitter, --link-loss, --link-stream and
  // --link-retransmit-ms: the simulated network, replacing the config's sim.network as a whole
  // when any of them is given ('given').
  struct Network {
    bool given = false;
    double delay_ms = 0.0;
    double jitter_ms = 0.0;
    std::string jitter = "normal";
    double loss = 0.0;
    bool stream = false;
    double retransmit_ms = 200.0;
  } network;
};

// The bridge process: a robot (the simulated one, ROS 1 or ROS 2 topics), the link to the planning
// servers and the control loop between them. Lifecycle:
//   Create  loads the config, applies the flags and checks everything that can be checked
//           without a server: the settings, the logging, the server addresses, the robot kind
//           and, for the simulator, the world, walls and robot model (the world is loaded).
//   Start   connects to the servers (waiting up to connect_timeout_s; unreachable servers are
//           the loop's to handle) and, for ROS, to the master (ROS 2: joins the DDS domain);
//           then builds the control loop.
//   Run     drives until the robot finishes or Stop(); for the simulator prints the outcome and
//           writes the trajectory.
// Stop may be called from any thread at any time (a signal thread): Run returns soon after,
// with the robot sent a zero command.
class BridgeApp {
 public:
  // InvalidArgument (or the loaders' errors) naming the file or field that is wrong.
  static absl::StatusOr<std::unique_ptr<BridgeApp>> Create(const BridgeAppOptions& options);
  ~BridgeApp();

  // Errors: the robot could not be reached (ROS master, topics).
  absl::Status Start();
  // The control loop's error (the robot's clock failed) or a trajectory that could not be
  // written; OK otherwise, including after Stop(). Call once, after Start.
  absl::Status Run();
  // Thread-safe; idempotent.
  void Stop();

  // The process's exit status after an OK Run: 0, or 3 when the simulated robot did not reach
  // the goal (a collision or a timeout).
  int exit_code() const { return exit_code_; }
  const BridgeSettings& settings() const { return settings_; }

 private:
  BridgeApp(BridgeSettings settings, const BridgeAppOptions& options);

  // Create's stages: the sim robot from the settings (world, walls, model).
  absl::Status PrepareSim();
  void WaitForServers();
  absl::Status ConnectRos();
  absl::Status ConnectRos2();
  // After the simulated run: the outcome lines, the trajectory file.
  absl::Status ReportSim();

  BridgeSettings settings_;
  BridgeAppOptions options_;
  std::unique_ptr<PlannerLink> link_;
  std::unique_ptr<AsyncPlanner> async_;        // the new link's requests (not with sync)
  std::unique_ptr<SimulatedNetwork> network_;  // the simulated robot's, in simulation time
  std::unique_ptr<SimRobot> sim_robot_;        // --robot sim
  std::unique_ptr<RobotBackend> ros_robot_;    // --robot ros or ros2
  RobotBackend* robot_ = nullptr;              // the one of the two in use
  std::string world_path_;                     // simulator: the resolved world file
  std::unique_ptr<ControlLoop> loop_;          // built by Start
  std::atomic<bool> stop_{false};
  int exit_code_ = 0;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_BRIDGE_APP_H_
