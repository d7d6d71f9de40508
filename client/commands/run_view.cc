#include "client/commands/run_view.h"

#include <cmath>

#include "absl/strings/str_format.h"
#include "core/common/rng.h"
#include "core/eval/trajectory_replay.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "core/sim/lidar_simulator.h"

namespace mirage::client {

absl::StatusOr<RunView> ViewFromRun(const std::string& world_path, const std::string& walls_path,
                                    const std::string& trajectory_path, double t) {
  absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(world_path, walls_path);
  if (!world.ok()) return world.status();
  absl::StatusOr<std::vector<sim::TrajectoryPoint>> trajectory =
      eval::ReadTrajectoryCsv(trajectory_path);
  if (!trajectory.ok()) return trajectory.status();
  const std::vector<sim::TrajectoryPoint>& points = *trajectory;
  if (points.size() < 2) {
    return absl::InvalidArgumentError(absl::StrFormat("'%s' has %d points; a view needs at least 2",
                                                      trajectory_path,
                                                      static_cast<int>(points.size())));
  }
  if (!std::isfinite(t) || t < points.front().t || t > points.back().t) {
    return absl::InvalidArgumentError(absl::StrFormat("time %g s is outside '%s' (%.2f .. %.2f s)",
                                                      t, trajectory_path, points.front().t,
                                                      points.back().t));
  }
  size_t i = 0;
  while (i + 1 < points.size() && points[i + 1].t <= t) ++i;
  // The velocity over the step around point i (forward difference at the start).
  const size_t a = i > 0 ? i - 1 : 0;
  const size_t b = a + 1;
  const double dt = points[b].t - points[a].t;
  RunView view;
  view.t = points[i].t;
  view.pose = {points[i].x, points[i].y, points[i].yaw};
  if (dt > 0.0) {
    const double dx = points[b].x - points[a].x, dy = points[b].y - points[a].y;
    const double heading = points[a].yaw;
    view.v = (dx * std::cos(heading) + dy * std::sin(heading)) / dt;
    view.w = geometry::NormalizeAngle(points[b].yaw - points[a].yaw) / dt;
  }
  view.lidar = sim::EpisodeConfig{}.lidar;
  const sim::LidarSimulator lidar(view.lidar, 0.0);
  common::Rng rng(1);
  lidar.Scan(view.pose, world->obstacles, rng, &view.ranges);
  view.goal_in_robot = view.pose.InverseTransform(world->goal);
  return view;
}

}  // namespace mirage::client
