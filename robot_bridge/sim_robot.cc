#include "robot_bridge/sim_robot.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"

namespace mirage::robot_bridge {

absl::Status SimRobotOptions::Validate() const {
  if (absl::Status s = episode.Validate(); !s.ok()) return s;
  if (!(real_time_factor > 0.0 && std::isfinite(real_time_factor))) {
    return absl::InvalidArgumentError(
        absl::StrCat("simulated robot: real_time_factor must be > 0, got ", real_time_factor));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<SimRobot>> SimRobot::Create(sim::BarnWorld world,
                                                           const SimRobotOptions& options) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  return std::unique_ptr<SimRobot>(new SimRobot(std::move(world), options));
}

absl::StatusOr<std::unique_ptr<SimRobot>> SimRobot::FromWorldFile(const std::string& world_path,
                                                                  const std::string& walls_path,
                                                                  const SimRobotOptions& options) {
  absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(world_path, walls_path);
  if (!world.ok()) return world.status();
  return Create(*std::move(world), options);
}

SimRobot::SimRobot(sim::BarnWorld world, const SimRobotOptions& options)
    : options_(options), episode_(std::move(world), options.episode) {
  Publish();  // the readings at t = 0 (the episode's first scan)
}

std::string SimRobot::Name() const {
  return absl::StrCat("sim (BARN world ", episode_.world().index, ")");
}

void SimRobot::Publish() {
  const sim::Observation& obs = episode_.Observe();
  // Sim time is a sum of sub-steps: a cut-off within a microsecond of a step includes it.
  constexpr double kSlack = 1e-6;
  const double scan_cut = options_.scan_dropout_after_s;
  const double odom_cut = options_.odom_dropout_after_s;
  if (scan_cut < 0.0 || obs.t <= scan_cut + kSlack) {
    if (!scan_.has_value()) {
      scan_.emplace();
      scan_->scan.layout = options_.episode.lidar;
    }
    scan_->stamp = obs.t;
    scan_->scan.ranges = obs.ranges;
  }
  if (odom_cut < 0.0 || obs.t <= odom_cut + kSlack) {
    odom_ = OdometryReading{obs.t, obs.pose, obs.velocity};
  }
}

void SimRobot::StepOnce() {
  if (pending_.has_value() && pending_->at < episode_.t() + period()) {
    episode_.Step(command_, episode_.SubstepAt(pending_->at - episode_.t()), pending_->cmd);
    command_ = pending_->cmd;
    pending_.reset();
  } else {
    episode_.Step(command_);
  }
  Publish();
}

std::chrono::steady_clock::time_point SimRobot::WallAt(double sim_t) {
  if (!wall_origin_.has_value()) {
    wall_origin_ = std::chrono::steady_clock::now() -
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(episode_.t() / options_.real_time_factor));
  }
  return *wall_origin_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(sim_t / options_.real_time_factor));
}

void SimRobot::CatchUp() {
  if (!options_.real_time) return;
  while (!episode_.done() && WallAt(episode_.t() + period()) <= std::chrono::steady_clock::now()) {
    StepOnce();
  }
}

double SimRobot::Now() {
  CatchUp();
  return episode_.t();
}

bool SimRobot::stop_requested() {
  absl::MutexLock lock(&stop_mutex_);
  return stop_;
}

void SimRobot::RequestStop() {
  absl::MutexLock lock(&stop_mutex_);
  stop_ = true;  // a SleepUntil waiting on it wakes as the lock is released
}

bool SimRobot::SleepUntil(std::chrono::steady_clock::time_point when) {
  absl::MutexLock lock(&stop_mutex_);
  return !stop_mutex_.AwaitWithTimeout(absl::Condition(&stop_),
                                       absl::FromChrono(when - std::chrono::steady_clock::now()));
}

absl::Status SimRobot::WaitUntil(double t) {
  if (!std::isfinite(t)) {
    return absl::InvalidArgumentError(absl::StrCat("WaitUntil: non-finite time ", t));
  }
  if (stop_requested()) return absl::CancelledError("simulated robot stopped");
  CatchUp();
  if (episode_.done()) return absl::CancelledError("simulated episode is over");
  const double half = 0.5 * period();
  while (!episode_.done() && episode_.t() + half <= t) {
    if (options_.real_time && !SleepUntil(WallAt(episode_.t() + period()))) {
      return absl::CancelledError("simulated robot stopped");
    }
    StepOnce();
  }
  return absl::OkStatus();
}

std::optional<ScanReading> SimRobot::LatestScan() {
  CatchUp();
  return scan_;
}

std::optional<OdometryReading> SimRobot::LatestOdometry() {
  CatchUp();
  return odom_;
}

std::optional<GoalReading> SimRobot::LatestGoal() { return GoalReading{1, episode_.world().goal}; }

namespace {
robot::Twist Finite(const robot::Twist& cmd) {
  return {std::isfinite(cmd.v) ? cmd.v : 0.0, std::isfinite(cmd.w) ? cmd.w : 0.0};
}
}  // namespace

void SimRobot::SendCommand(const robot::Twist& cmd) {
  command_ = Finite(cmd);
  pending_.reset();
}

void SimRobot::SendCommandAt(const robot::Twist& cmd, double at) {
  if (!(at > episode_.t())) {  // now (or in the past, or not a time): at once
    SendCommand(cmd);
    return;
  }
  pending_ = Pending{Finite(cmd), at};
}

void SimRobot::ReportGoalReached(uint64_t sequence) { goal_reached_sequence_ = sequence; }

}  // namespace mirage::robot_bridge
