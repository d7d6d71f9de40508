#include "core/sim/episode.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/atomic_file.h"
#include "core/common/rng.h"
#include "core/sim/lidar_simulator.h"

namespace mirage::sim {

absl::Status EpisodeConfig::Validate() const {
  if (absl::Status s = limits.Validate(); !s.ok()) return s;
  if (absl::Status s = lidar.Validate(); !s.ok()) return s;
  if (absl::Status s = collision_box.Validate(); !s.ok()) return s;
  if (!(control_period > 0.0 && control_period <= 1.0) || substeps < 1 || substeps > 1000 ||
      !(lidar_noise_std >= 0.0) || !(timer_start_distance >= 0.0)) {
    return absl::InvalidArgumentError(
        "episode needs control_period in (0, 1], substeps in [1, 1000], noise and timer "
        "distance >= 0");
  }
  return absl::OkStatus();
}

EpisodeResult RunEpisode(const BarnWorld& world, const EpisodeConfig& config,
                         const Controller& controller) {
  EpisodeResult result;
  common::Rng rng(config.seed);
  const LidarSimulator lidar(config.lidar, config.lidar_noise_std);
  robot::Unicycle robot(config.limits, world.start);
  const double dt = config.control_period / config.substeps;
  double t = 0.0;
  double timer_start = -1.0;  // not started
  Observation obs;
  obs.goal = world.goal;
  result.trajectory.push_back({0.0, world.start.x, world.start.y, world.start.yaw});
  auto on_timer = [&] { return timer_start < 0.0 ? 0.0 : t - timer_start; };
  while (true) {
    obs.t = t;
    obs.pose = robot.pose();
    obs.velocity = robot.velocity();
    lidar.Scan(robot.pose(), world.obstacles, rng, &obs.ranges);
    const robot::Twist command = controller(obs);
    ++result.steps;
    for (int k = 0; k < config.substeps; ++k) {
      robot.Step(command, dt);
      t += dt;
      const geometry::Pose2& p = robot.pose();
      result.trajectory.push_back({t, p.x, p.y, p.yaw});
      if (timer_start < 0.0 &&
          (p.Position() - world.start.Position()).Norm() >= config.timer_start_distance) {
        timer_start = t;
      }
      if (Collides(config.collision_box, p, world.obstacles)) {
        result.collision = true;
        result.time = on_timer();
        return result;
      }
      if ((p.Position() - world.goal).Norm() <= world.goal_tolerance) {
        result.success = true;
        result.time = on_timer();
        result.score = BarnScore(true, result.time, world.optimal_time_official, 2.0);
        result.score_4_8 = BarnScore(true, result.time, world.optimal_time_official, 4.0);
        return result;
      }
    }
    // The limit runs on the BARN timer; a robot that never starts moving times out on the
    // run's own clock.
    if ((timer_start < 0.0 ? t : on_timer()) >= world.time_limit) {
      result.timeout = true;
      result.time = on_timer();
      return result;
    }
  }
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
