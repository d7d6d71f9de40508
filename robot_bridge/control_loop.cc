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
  return navigator.Validate();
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

ControlLoop::ControlLoop(const ControlLoopConfig& config, RobotBackend* robot, PlannerLink* link)
    : config_(config), robot_(robot), link_(link), navigator_(config.navigator) {
  start_wall_ = SteadySeconds();
}

void ControlLoop::Halt(CycleState state, const std::string& reason) {
  report_.state = state;
  report_.reason = reason;
  report_.command = robot::Twist{0.0, 0.0};
  robot_->SendCommand(report_.command);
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
  const auto sent = std::chrono::steady_clock::now();
  const auto deadline =
      sent + std::chrono::microseconds(static_cast<int64_t>(config_.request_deadline_s() * 1e6));
  absl::StatusOr<v1::PlanResponse> answer = link_->Plan(request_, deadline);
  report_.request_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count();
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

void ControlLoop::Drive(const v1::PlanResponse& response, const OdometryReading& odom) {
  const double v = response.cmd().v(), w = response.cmd().w();
  if (!std::isfinite(v) || !std::isfinite(w)) {
    Halt(CycleState::kStopped, absl::StrFormat("non-finite command (%g, %g)", v, w));
    return;
  }
  // Within the bounds, and reachable from the measured velocity in one period.
  report_.command = config_.limits.Step(odom.velocity, robot::Twist{v, w}, config_.period());
  report_.state = CycleState::kDriving;
  request_ms_.Record(report_.request_ms);
  report_.mode = response.mode();
  report_.server = link_->last_server();
  state_ = response.planner_state();
  robot_->SendCommand(report_.command);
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
