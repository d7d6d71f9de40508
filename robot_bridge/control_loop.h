#ifndef MIRAGE_ROBOT_BRIDGE_CONTROL_LOOP_H_
#define MIRAGE_ROBOT_BRIDGE_CONTROL_LOOP_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "core/navigation/navigator.h"
#include "core/planning/planner.h"
#include "core/remote/auto_switch.h"
#include "core/remote/horizon_client.h"
#include "core/robot/unicycle.h"
#include "mirage/v1/planner_service.pb.h"
#include "robot_bridge/latency_histogram.h"
#include "robot_bridge/pipelined_planning.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/request_pool.h"
#include "robot_bridge/robot_backend.h"
#include "robot_bridge/simulated_network.h"

namespace mirage::robot_bridge {

// How the bridge talks to the planner (docs/remote_planning.md).
enum class LinkMode {
  kSync,        // one request per cycle, answered within the deadline or a stop
  kPredictive,  // pipelined requests, command horizons, the robot's own check of each command
  kAuto,        // sync while the measured round trip fits the deadline, predictive beyond
};
const char* LinkModeName(LinkMode mode);
// "sync", "predictive" or "auto"; InvalidArgument otherwise.
absl::Status ParseLinkMode(const std::string& name, LinkMode* out);

struct ControlLoopConfig {
  double rate_hz = 20.0;  // control cycles per second
  std::string policy = "lfh-1.0";
  // Each request must be answered within this fraction of the control period, so a late
  // answer never drives the robot on an old scan (a stop instead).
  double deadline_fraction = 0.8;
  // > 0: each request's deadline (seconds) instead. For a simulated robot that waits for its
  // commands, so that an evaluation through the servers does not depend on the machine's load.
  double request_timeout_s = 0.0;
  // The deadline of each request, seconds.
  double request_deadline_s() const {
    return request_timeout_s > 0.0 ? request_timeout_s : period() * deadline_fraction;
  }
  // A scan or odometry older than this stops the robot (seconds on the robot's clock). With the
  // defaults a sensor that goes quiet stops the robot within 150 ms + one period = 200 ms.
  double scan_timeout_s = 0.15;
  double odom_timeout_s = 0.15;
  // Bridge-side bounds: commands are clamped into the velocity bounds, and each component may
  // move from the measured velocity by at most accel * period (what the base can reach in one
  // cycle). A safety stop (below) is a zero command at once, not ramped.
  robot::Limits limits;
  navigation::NavigatorConfig navigator;
  bool global_path = true;  // send the navigator's path with each request
  double max_speed = 0.0;   // PlanRequest.max_speed (0: the policy's own)
  LinkMode link_mode = LinkMode::kSync;
  // The new link's settings (horizon_steps, max_in_flight, the round-trip estimate, the onboard
  // check); its period is always period().
  remote::HorizonClientConfig horizon;
  remote::HorizonClientConfig HorizonConfig() const {
    remote::HorizonClientConfig h = horizon;
    h.period_s = period();
    h.limits = limits;
    return h;
  }

  double period() const { return 1.0 / rate_hz; }
  absl::Status Validate() const;
};

// Why a cycle's command is what it is.
enum class CycleState {
  kDriving,         // the server's command (within the bridge's limits)
  kWaitingForGoal,  // no goal yet: zero
  kGoalReached,     // within the goal tolerance: zero, reported once
  kStopped,         // safety stop: zero (see CycleReport::reason)
};

const char* CycleStateName(CycleState state);

struct CycleReport {
  int64_t cycle = 0;
  double t = 0.0;       // robot clock at the cycle's start
  double wall_s = 0.0;  // steady clock, seconds since the loop started
  CycleState state = CycleState::kWaitingForGoal;
  std::string reason;    // for kStopped: what failed ("scan stale 0.21 s", "server: ...")
  robot::Twist command;  // what was sent
  v1::Mode mode = v1::MODE_UNSPECIFIED;  // the server's mode when driving
  double request_ms = 0.0;               // round trip of the request (0 when none was sent)
  std::string server;                    // the replica that answered
};

struct LoopStats {
  int64_t cycles = 0;
  int64_t driving = 0;
  int64_t stopped = 0;      // cycles with a safety stop
  int64_t stop_events = 0;  // times the loop went from not stopped to stopped
  int64_t request_errors = 0;
  int64_t overruns = 0;         // cycles that started late by more than a period
  int64_t pipelined = 0;        // cycles run on the new link
  int64_t onboard_slowed = 0;   // its commands the robot's own check slowed...
  int64_t onboard_stopped = 0;  // ...or turned in place or stopped
  bool goal_reached = false;
  std::string first_stop_reason;
};

// The bridge's control loop: every period, the latest scan + odometry + goal -> robot-side
// navigation (rolling map, global path, goal and progress checks) -> PlanRequest -> one of the
// planning servers -> limits -> the robot's motors. A safety watchdog commands zero velocity
// whenever the scan or odometry is stale, the server errors, times out or disappears, or the
// answer is not a finite command, says why in the log on each change, and resumes on its own
// when things recover. The planner state bytes travel from each answer into the next request
// (cleared after a failed cycle, as the evaluation does).
class ControlLoop {
 public:
  using Observer = std::function<void(const CycleReport&)>;

  // 'robot', 'link', 'pool' and 'network' must outlive the loop. 'config' must be valid.
  // 'pool' carries the new link's requests: needed unless config.link_mode is kSync or there is
  // a 'network'. 'network': a simulated network in front of a simulated robot, which both links
  // then cross (the old one's deadline is then deadline_fraction x period on the robot's clock,
  // and request_timeout_s is how long the robot waits for the server).
  ControlLoop(const ControlLoopConfig& config, RobotBackend* robot, PlannerLink* link,
              RequestPool* pool = nullptr, SimulatedNetwork* network = nullptr);

  // One cycle at the robot's current time; its report.
  const CycleReport& RunCycle();
  // Cycles at the configured rate until the robot finishes, 'stop' turns true, or the robot's
  // clock fails (its status; OK otherwise). 'observer' sees every cycle's report.
  absl::Status Run(const std::atomic<bool>& stop, const Observer& observer = nullptr);

  const LoopStats& stats() const { return stats_; }
  // The 'p'-th percentile (nearest rank, p in (0, 100]) of the answered requests' round trips,
  // milliseconds; 0 before any. An estimate within 1 % from 1 us to 60 s (LatencyHistogram).
  double RequestMsPercentile(double p) const { return request_ms_.Percentile(p); }
  // The answered requests' round trips (ms) since the loop started: count, min, max, mean,
  // percentiles, in constant memory however long the loop runs.
  const LatencyHistogram& request_ms() const { return request_ms_; }

 private:
  // RunCycle's stages, in order. Each that returns false (or a fault) has halted the robot
  // and filled the report: the cycle ends there.
  // A fresh report at the robot's current time, which it returns.
  double BeginCycle();
  // No goal: waiting. A new goal (sequence): to the navigator, the planner state cleared.
  bool TrackGoal(const std::optional<GoalReading>& goal);
  // Why the readings cannot be planned on at robot time 't' (missing, stale, malformed);
  // empty when they can.
  std::string SensorFault(double t, const std::optional<ScanReading>& scan,
                          const std::optional<OdometryReading>& odom) const;
  // Within the goal's tolerance: reported once per goal, zero command; true then.
  bool StopAtGoal(const navigation::NavigationStatus& nav);
  // request_ to a server within the deadline; false (a stop) on any error.
  bool RequestPlan(v1::PlanResponse* response);
  // The same across the simulated network: the answer (or the stop) takes effect when it is back.
  bool RequestPlanSimulated(v1::PlanResponse* response);
  // The old link's deadline, seconds.
  double SyncDeadline() const;
  // 'cmd' to the motors, at apply_at_ when this cycle's answer is still on its way.
  void Send(const robot::Twist& cmd);
  // The answer's command within the bridge's limits to the motors (a stop when not finite).
  void Drive(const v1::PlanResponse& response, const OdometryReading& odom);
  // 'cmd' (from 'server', in 'mode') within the bridge's limits to the motors.
  void DriveCommand(robot::Twist cmd, v1::Mode mode, const std::string& server,
                    const OdometryReading& odom);
  // Whether this cycle runs on the new link (kAuto: once the old one's round trip is too long).
  bool Pipelined() const;
  // The new link's cycle: the horizon's step for now, checked, or a stop.
  void DrivePipelined(double t, const ScanReading& scan, const OdometryReading& odom);

  // Zero command with 'state' (and 'reason' when stopped).
  void Halt(CycleState state, const std::string& reason);
  void BuildRequest(const ScanReading& scan, const OdometryReading& odom,
                    const navigation::NavigationStatus& nav, geometry::Vec2 goal);

  ControlLoopConfig config_;
  RobotBackend* robot_;
  PlannerLink* link_;
  navigation::Navigator navigator_;
  uint64_t goal_sequence_ = 0;
  bool goal_reported_ = false;
  planning::PlanInput input_;  // reused every cycle
  v1::PlanRequest request_;    // reused every cycle
  std::string state_;          // planner_state from the last answer
  CycleReport report_;
  LoopStats stats_;
  bool stopped_ = false;     // the last cycle was a safety stop
  std::string last_reason_;  // logged on change only
  double start_wall_ = 0.0;
  LatencyHistogram request_ms_;                   // answered requests' round trips
  std::unique_ptr<PipelinedPlanning> pipelined_;  // the new link (not with kSync)
  SimulatedNetwork* network_;                     // or nullptr
  double apply_at_ = -1.0;  // this cycle's command reaches the motors then (simulated network)
  remote::AutoSwitch auto_switch_;  // kAuto: the old link's round trips
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_CONTROL_LOOP_H_
