#include "core/eval/closed_loop.h"

#include <utility>
#include <vector>

#include "core/common/percentile.h"
#include "core/eval/navigation_feed.h"

namespace mirage::eval {

void FinishRecord(std::vector<double>* compute_us, RunRecord* record) {
  const std::vector<sim::TrajectoryPoint>& path = record->result.trajectory;
  for (size_t k = 1; k < path.size(); ++k) {
    record->path_length +=
        (geometry::Vec2{path[k].x, path[k].y} - geometry::Vec2{path[k - 1].x, path[k - 1].y})
            .Norm();
  }
  record->compute_us_p50 = common::Percentile(compute_us, 50.0);
  record->compute_us_p99 = common::Percentile(compute_us, 99.0);
}

RunRecord RunClosedLoop(const sim::BarnWorld& world, const planning::Planner& planner,
                        const ClosedLoopConfig& config, uint64_t seed) {
  if (config.link.mode != LinkMode::kNone) return RunOverLink(world, planner, config, seed);
  RunRecord record;
  record.world = world.index;
  record.seed = seed;
  sim::EpisodeConfig episode = config.episode;
  episode.seed = seed;
  NavigationFeed feed(world, config, episode.lidar, &record);

  const sim::Controller controller = [&](const sim::Observation& obs) -> robot::Twist {
    planning::PlanInput& input = feed.Update(obs);
    absl::StatusOr<planning::PlanOutput> output = feed.Timed([&] { return planner.Plan(input); });
    NavigationFeed::CheckFinite(&output);
    feed.Count(output, obs.t);
    if (!output.ok()) {
      input.state.clear();
      return robot::Twist{0.0, 0.0};
    }
    input.state = std::move(output->state);
    return output->cmd;
  };

  record.result = sim::RunEpisode(world, episode, controller);
  FinishRecord(feed.compute_us(), &record);
  return record;
}

}  // namespace mirage::eval
