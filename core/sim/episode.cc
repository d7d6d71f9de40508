#include "core/sim/episode.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/atomic_file.h"

namespace mirage::sim {

absl::Status EpisodeConfig::Validate() const {
  if (absl::Status s = limits.Validate(); !s.ok()) return s;
  if (absl::Status s = lidar.Validate(); !s.ok()) return s;
  if (absl::Status s = collision_outline.Validate(); !s.ok()) return s;
  if (!(control_period > 0.0 && control_period <= 1.0) || substeps < 1 || substeps > 1000 ||
      !(lidar_noise_std >= 0.0) || !(timer_start_distance >= 0.0)) {
    return absl::InvalidArgumentError(
        "episode needs control_period in (0, 1], substeps in [1, 1000], noise and timer "
        "distance >= 0");
  }
  return absl::OkStatus();
}

Episode::Episode(BarnWorld world, const EpisodeConfig& config)
    : world_(std::move(world)),
      config_(config),
      rng_(config.seed),
      lidar_(config.lidar, config.lidar_noise_std),
      robot_(config.robot_model ? config.robot_model(world_.obstacles, world_.start, config.seed)
                                : MakeKinematicModel(config.limits, config.collision_outline,
                                                     world_.obstacles, world_.start)),
      dt_(config.control_period / config.substeps) {
  observation_.goal = world_.goal;
  result_.trajectory.push_back({0.0, world_.start.x, world_.start.y, world_.start.yaw});
}

const Observation& Episode::Observe() {
  if (!observed_) {
    observation_.t = t_;
    observation_.pose = robot_->OdometryPose();
    observation_.velocity = robot_->OdometryVelocity();
    lidar_.Scan(robot_->TruePose(), world_.obstacles, rng_, &observation_.ranges);
    observed_ = true;
  }
  return observation_;
}

void Episode::Finish(bool success, bool collision, bool timeout) {
  done_ = true;
  result_.success = success;
  result_.collision = collision;
  result_.timeout = timeout;
  result_.time = OnTimer();
  if (success) {
    result_.score = BarnScore(true, result_.time, world_.optimal_time_official, 2.0);
    result_.score_4_8 = BarnScore(true, result_.time, world_.optimal_time_official, 4.0);
  }
}

void Episode::Step(const robot::Twist& command) { Step(command, 0, command); }

int Episode::SubstepAt(double s) const {
  if (!(s > 0.0)) return 0;
  return std::min(config_.substeps, static_cast<int>(std::ceil(s / dt_ - 1e-9)));
}

void Episode::Step(const robot::Twist& before, int switch_substep, const robot::Twist& command) {
  if (done_) return;
  Observe();  // this step's scan is drawn whether or not the caller looked at it
  observed_ = false;
  ++result_.steps;
  for (int k = 0; k < config_.substeps; ++k) {
    robot_->Step(k < switch_substep ? before : command, dt_);
    t_ += dt_;
    const geometry::Pose2 p = robot_->TruePose();
    result_.trajectory.push_back({t_, p.x, p.y, p.yaw});
    if (timer_start_ < 0.0 &&
        (p.Position() - world_.start.Position()).Norm() >= config_.timer_start_distance) {
      timer_start_ = t_;
    }
    if (robot_->Collided()) {
      Finish(false, true, false);
      return;
    }
    if ((p.Position() - world_.goal).Norm() <= world_.goal_tolerance) {
      Finish(true, false, false);
      return;
    }
  }
  // The limit runs on the BARN timer; a robot that never starts moving times out on the
  // run's own clock.
  if ((timer_start_ < 0.0 ? t_ : OnTimer()) >= world_.time_limit) Finish(false, false, true);
}

EpisodeResult RunEpisode(const BarnWorld& world, const EpisodeConfig& config,
                         const Controller& controller) {
  Episode episode(world, config);
  while (!episode.done()) episode.Step(controller(episode.Observe()));
  return episode.result();
}

absl::Status WriteTrajectoryCsv(const std::string& path,
                                const std::vector<TrajectoryPoint>& trajectory) {
  std::string csv = "t,x,y,yaw\n";
  for (const TrajectoryPoint& p : trajectory) {
    absl::StrAppend(&csv, absl::StrFormat("%.4f,%.6f,%.6f,%.6f\n", p.t, p.x, p.y, p.yaw));
  }
  return common::WriteFileAtomically(path, csv);
}

}  // namespace mirage::sim
