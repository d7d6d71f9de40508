#include "core/eval/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/common/percentile.h"

namespace mirage::eval {

RunRecord RunClosedLoop(const sim::BarnWorld& world, const planning::Planner& planner,
                        const ClosedLoopConfig& config, uint64_t seed) {
  RunRecord record;
  record.world = world.index;
  record.seed = seed;
  sim::EpisodeConfig episode = config.episode;
  episode.seed = seed;

  navigation::Navigator navigator(config.navigator);
  navigator.SetGoal(world.goal);
  planning::PlanInput input;  // reused: the scan buffer and path keep their capacity
  input.scan.layout = episode.lidar;
  input.max_speed = config.max_speed;
  std::vector<double> compute_us;
  bool was_stuck = false;

  const sim::Controller controller = [&](const sim::Observation& obs) -> robot::Twist {
    ++record.cycles;
    const navigation::NavigationStatus& nav =
        navigator.Update(obs.t, obs.pose, episode.lidar, obs.ranges.data());
    if (nav.stuck) {
      ++record.stuck_cycles;
      if (!was_stuck) ++record.stuck_events;
    }
    was_stuck = nav.stuck;
    if (!nav.has_path) ++record.no_path_cycles;

    // World (= odometry) frame -> robot base frame at the time of the scan.
    input.scan.ranges.assign(obs.ranges.begin(), obs.ranges.end());
    input.goal = obs.pose.InverseTransform(obs.goal);
    input.velocity = obs.velocity;
    if (config.global_path && nav.has_path) {
      input.global_path = nav.path;  // the navigator gives it in the robot frame already
    } else {
      input.global_path.clear();
    }

    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<planning::PlanOutput> output = planner.Plan(input);
    const auto end = std::chrono::steady_clock::now();
    compute_us.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    if (output.ok() && !(std::isfinite(output->cmd.v) && std::isfinite(output->cmd.w))) {
      output = absl::InternalError(
          absl::StrFormat("non-finite command (%g, %g)", output->cmd.v, output->cmd.w));
    }
    if (!output.ok()) {
      if (record.plan_errors++ == 0) {
        record.first_error = absl::StrFormat("t = %.2f s: %s", obs.t, output.status().ToString());
      }
      input.state.clear();
      return robot::Twist{0.0, 0.0};
    }
    const int mode = static_cast<int>(output->mode);
    if (mode >= 0 && mode < kModeCount) ++record.mode_counts[mode];
    input.state = std::move(output->state);
    return output->cmd;
  };

  record.result = sim::RunEpisode(world, episode, controller);
  const std::vector<sim::TrajectoryPoint>& path = record.result.trajectory;
  for (size_t k = 1; k < path.size(); ++k) {
    record.path_length +=
        (geometry::Vec2{path[k].x, path[k].y} - geometry::Vec2{path[k - 1].x, path[k - 1].y})
            .Norm();
  }
  record.compute_us_p50 = common::Percentile(&compute_us, 50.0);
  record.compute_us_p99 = common::Percentile(&compute_us, 99.0);
  return record;
}

}  // namespace mirage::eval
