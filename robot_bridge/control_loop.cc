#include "robot_bridge/control_loop.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "logging/logging.h"
#include "proto/convert/plan_request.h"

namespace mirage::robot_bridge {
namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

absl::Status ControlLoopConfig::Validate() const {
  if (!(std::isfinite(rate_hz) && rate_hz >= 1.0 && rate_hz <= 1000.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("rate_hz must be in [1, 1000] (got ", rate_hz, ")"));
  }
  if (policy.empty()) return absl::InvalidArgumentError("policy is empty");
  if (!(deadline_fraction > 0.0 && deadline_fraction <= 1.0)) {
    return absl::InvalidArgumentError("deadline_fraction must be in (0, 1]");
  }
  if (!(request_timeout_s >= 0.0 && request_timeout_s <= 60.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("request_timeout_s must be in [0, 60] (got ", request_timeout_s, ")"));
  }
  if (!(scan_timeout_s > 0.0 && std::isfinite(scan_timeout_s))) {
    return absl::InvalidArgumentError("scan_timeout_s must be > 0");
  }
  if (!(odom_timeout_s > 0.0 && std::isfinite(odom_timeout_s))) {
    return absl::InvalidArgumentError("odom_timeout_s must be > 0");
  }
  if (!(max_speed >= 0.0 && std::isfinite(max_speed))) {
    return absl::InvalidArgumentError("max_speed must be >= 0");
  }
  if (absl::Status s = limits.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("limits: ", s.message()));
  }
  if (link_mode != LinkMode::kSync) {  // the old link has no horizon (and any rate_hz)
    if (absl::Status s = HorizonConfig().Validate(); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("link: ", s.message()));
    }
  }
  return navigator.Validate();
}

const char* LinkModeName(LinkMode mode) {
  switch (mode) {
    case LinkMode::kSync:
      return "sync";
    case LinkMode::kPredictive:
      return "predictive";
    case LinkMode::kAuto:
      return "auto";
  }
  return "unknown";
}

absl::Status ParseLinkMode(const std::string& name, LinkMode* out) {
  for (LinkMode m : {LinkMode::kSync, LinkMode::kPredictive, LinkMode::kAuto}) {
    if (name == LinkModeName(m)) {
      *out = m;
      return absl::OkStatus();
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat("link mode '", name, "' is not one of sync, predictive, auto"));
}

const char* CycleStateName(CycleState state) {
  switch (state) {
    case CycleState::kDriving:
      return "driving";
    case CycleState::kWaitingForGoal:
      return "waiting for a goal";
    case CycleState::kGoalReached:
      return "goal reached";
    case CycleState::kStopped:
      return "stopped";
  }
  return "?";
}

ControlLoop::ControlLoop(const ControlLoopConfig& config, RobotBackend* robot, PlannerLink* link,
                         RequestPool* pool, SimulatedNetwork* network)
    : config_(config),
      robot_(robot),
      link_(link),
      navigator_(config.navigator),
      network_(network),
      auto_switch_(SyncDeadline()) {  // config_ and network_ are set by then
  start_wall_ = SteadySeconds();
  if (pool == nullptr) pool = network;
  if (config_.link_mode != LinkMode::kSync && pool != nullptr) {
    pipelined_ = std::make_unique<PipelinedPlanning>(config_.HorizonConfig(), pool);
  }
}

double ControlLoop::SyncDeadline() const {
  return network_ != nullptr ? config_.period() * config_.deadline_fraction
                             : config_.request_deadline_s();
}

void ControlLoop::Send(const robot::Twist& cmd) {
  if (apply_at_ > report_.t) {
    robot_->SendCommandAt(cmd, apply_at_);
  } else {
    robot_->SendCommand(cmd);
  }
}

void ControlLoop::Halt(CycleState state, const std::string& reason) {
  report_.state = state;
  report_.reason = reason;
  report_.command = robot::Twist{0.0, 0.0};
  Send(report_.command);
  if (state == CycleState::kStopped) {
    ++stats_.stopped;
    if (!stopped_) {
      ++stats_.stop_events;
      if (stats_.first_stop_reason.empty()) stats_.first_stop_reason = reason;
    }
    stopped_ = true;
    state_.clear();  // the next request starts afresh, as after a failed cycle in evaluation
  } else {
    stopped_ = false;
  }
  // The reason's kind, without its changing numbers, decides whether this is news.
  const std::string kind =
      absl::StrCat(CycleStateName(state), ": ", reason.substr(0, reason.find(" (")));
  if (kind != last_reason_) {
    if (state == CycleState::kStopped) {
      logging::Warn("safety stop", {{"reason", reason}, {"t", report_.t}});
    } else {
      logging::Info(CycleStateName(state), {{"t", report_.t}});
    }
    last_reason_ = kind;
  }
}

void ControlLoop::BuildRequest(const ScanReading& scan, const OdometryReading& odom,
                               const navigation::NavigationStatus& nav, geometry::Vec2 goal) {
  input_.scan = scan.scan;
  input_.goal = odom.pose.InverseTransform(goal);
  input_.velocity = odom.velocity;
  input_.global_path.clear();
  if (config_.global_path && nav.has_path) input_.global_path = nav.path;  // robot frame already
  input_.max_speed = config_.max_speed;
  input_.state = state_;
  proto_convert::ToPlanRequest(config_.policy, input_, &request_);
}

// A cycle is a pipeline of stages; each one that ends the cycle early has set the report (and
// sent the zero command) itself.
const CycleReport& ControlLoop::RunCycle() {
  const double t = BeginCycle();
  const std::optional<GoalReading> goal = robot_->LatestGoal();
  if (!TrackGoal(goal)) return report_;
  const std::optional<ScanReading> scan = robot_->LatestScan();
  const std::optional<OdometryReading> odom = robot_->LatestOdometry();
  if (const std::string fault = SensorFault(t, scan, odom); !fault.empty()) {
    Halt(CycleState::kStopped, fault);
    return report_;
  }
  const navigation::NavigationStatus& nav =
      navigator_.Update(t, odom->pose, scan->scan.layout, scan->scan.ranges.data());
  if (StopAtGoal(nav)) return report_;
  BuildRequest(*scan, *odom, nav, goal->goal);
  if (Pipelined()) {
    DrivePipelined(t, *scan, *odom);
    return report_;
  }
  v1::PlanResponse response;
  if (!RequestPlan(&response)) return report_;
  Drive(response, *odom);
  return report_;
}

double ControlLoop::BeginCycle() {
  const double t = robot_->Now();
  report_ = CycleReport{};
  report_.cycle = stats_.cycles++;
  report_.t = t;
  report_.wall_s = SteadySeconds() - start_wall_;
  apply_at_ = -1.0;
  return t;
}

bool ControlLoop::TrackGoal(const std::optional<GoalReading>& goal) {
  if (!goal.has_value()) {
    Halt(CycleState::kWaitingForGoal, "");
    return false;
  }
  if (goal->sequence != goal_sequence_) {
    goal_sequence_ = goal->sequence;
    goal_reported_ = false;
    navigator_.SetGoal(goal->goal);
    state_.clear();
    if (pipelined_) pipelined_->Reset();
    logging::Info("new goal",
                  {{"sequence", goal->sequence}, {"x", goal->goal.x}, {"y", goal->goal.y}});
  }
  return true;
}

std::string ControlLoop::SensorFault(double t, const std::optional<ScanReading>& scan,
                                     const std::optional<OdometryReading>& odom) const {
  if (!scan.has_value()) return "no scan yet";
  if (!odom.has_value()) return "no odometry yet";
  if (t - scan->stamp > config_.scan_timeout_s) {
    return absl::StrFormat("scan stale (%.3f s old)", t - scan->stamp);
  }
  if (t - odom->stamp > config_.odom_timeout_s) {
    return absl::StrFormat("odometry stale (%.3f s old)", t - odom->stamp);
  }
  if (static_cast<int>(scan->scan.ranges.size()) != scan->scan.layout.beams) {
    return "scan has the wrong number of ranges";
  }
  return "";
}

bool ControlLoop::StopAtGoal(const navigation::NavigationStatus& nav) {
  if (!nav.goal_reached) return false;
  if (!goal_reported_) {
    robot_->ReportGoalReached(goal_sequence_);
    goal_reported_ = true;
    stats_.goal_reached = true;
  }
  Halt(CycleState::kGoalReached, "");
  return true;
}

bool ControlLoop::RequestPlan(v1::PlanResponse* response) {
  if (network_ != nullptr) return RequestPlanSimulated(response);
  const auto sent = std::chrono::steady_clock::now();
  const auto deadline =
      sent + std::chrono::microseconds(static_cast<int64_t>(config_.request_deadline_s() * 1e6));
  absl::StatusOr<v1::PlanResponse> answer = link_->Plan(request_, deadline);
  report_.request_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count();
  // kAuto's measure of the old link: an answer's round trip, a missed deadline as the deadline
  // (a lower bound), and how many were missed in a row.
  if (absl::IsDeadlineExceeded(answer.status())) {
    auto_switch_.OnMiss(config_.request_deadline_s());
  } else {
    auto_switch_.OnAnswer(report_.request_ms / 1e3);
  }
  if (!answer.ok()) {
    ++stats_.request_errors;
    Halt(CycleState::kStopped,
         absl::StrCat("server: ", absl::StatusCodeToString(answer.status().code()), " (",
                      answer.status().message(), ")"));
    return false;
  }
  *response = *std::move(answer);
  return true;
}

bool ControlLoop::RequestPlanSimulated(v1::PlanResponse* response) {
  const double t = report_.t, deadline = SyncDeadline();
  SimulatedNetwork::Exchange x = network_->Call(request_, t, deadline);
  const bool in_time = x.arrives_at && *x.arrives_at - t <= deadline;
  // What the robot learns: the round trip of an answer in time, or that the deadline passed
  // (the command before holds until then).
  apply_at_ = in_time ? *x.arrives_at : t + deadline;
  report_.request_ms = 1e3 * (apply_at_ - t);
  if (in_time) {
    auto_switch_.OnAnswer(apply_at_ - t);
  } else {
    auto_switch_.OnMiss(deadline);
  }
  if (!x.response.ok()) {
    ++stats_.request_errors;
    Halt(CycleState::kStopped,
         absl::StrCat("server: ", absl::StatusCodeToString(x.response.status().code()), " (",
                      x.response.status().message(), ")"));
    return false;
  }
  *response = *std::move(x.response);
  return true;
}

void ControlLoop::Drive(const v1::PlanResponse& response, const OdometryReading& odom) {
  const double v = response.cmd().v(), w = response.cmd().w();
  if (!std::isfinite(v) || !std::isfinite(w)) {
    Halt(CycleState::kStopped, absl::StrFormat("non-finite command (%g, %g)", v, w));
    return;
  }
  request_ms_.Record(report_.request_ms);
  state_ = response.planner_state();
  DriveCommand(robot::Twist{v, w}, response.mode(), link_->last_server(), odom);
}

bool ControlLoop::Pipelined() const {
  if (!pipelined_) return false;
  if (config_.link_mode == LinkMode::kPredictive) return true;
  return auto_switch_.Predictive();  // kAuto (remote::AutoSwitch)
}

void ControlLoop::DrivePipelined(double t, const ScanReading& scan, const OdometryReading& odom) {
  ++stats_.pipelined;
  const PipelinedCycle c =
      pipelined_->Cycle(t, scan.scan, t - scan.stamp, odom.velocity, &request_);
  stats_.request_errors += c.errors;
  if (c.answers > 0) {
    report_.request_ms = c.rtt_ms;
    request_ms_.Record(c.rtt_ms);
  }
  if (!c.has_command) {
    Halt(CycleState::kStopped, c.reason);
    return;
  }
  if (c.verdict == remote::Verdict::kSlowed) ++stats_.onboard_slowed;
  if (c.verdict == remote::Verdict::kTurning || c.verdict == remote::Verdict::kStopped) {
    ++stats_.onboard_stopped;
  }
  if (c.verdict == remote::Verdict::kStopped || !std::isfinite(c.cmd.v) ||
      !std::isfinite(c.cmd.w)) {
    Halt(CycleState::kStopped, "onboard check: no safe command in the newest scan");
    return;
  }
  DriveCommand(c.cmd, c.mode, c.server, odom);
}

void ControlLoop::DriveCommand(robot::Twist cmd, v1::Mode mode, const std::string& server,
                               const OdometryReading& odom) {
  // Within the bounds, and reachable from the measured velocity in one period.
  report_.command = config_.limits.Step(odom.velocity, cmd, config_.period());
  report_.state = CycleState::kDriving;
  report_.mode = mode;
  report_.server = server;
  Send(report_.command);
  ++stats_.driving;
  if (stopped_ || last_reason_ != "driving") {
    logging::Info(stopped_ ? "resumed" : "driving",
                  {{"t", report_.t}, {"server", report_.server}, {"policy", config_.policy}});
    last_reason_ = "driving";
  }
  stopped_ = false;
}

absl::Status ControlLoop::Run(const std::atomic<bool>& stop, const Observer& observer) {
  const double period = config_.period();
  double next = robot_->Now();
  while (!stop.load() && !robot_->Finished()) {
    const CycleReport& report = RunCycle();
    if (observer) observer(report);
    next += period;
    const double now = robot_->Now();
    if (now > next + period) {  // fell behind: skip the missed cycles rather than rush them
      ++stats_.overruns;
      next = now;
    }
    if (absl::Status s = robot_->WaitUntil(next); !s.ok()) {
      robot_->SendCommand(robot::Twist{0.0, 0.0});
      return absl::IsCancelled(s) ? absl::OkStatus() : s;
    }
  }
  robot_->SendCommand(robot::Twist{0.0, 0.0});
  return absl::OkStatus();
}

}  // namespace mirage::robot_bridge
