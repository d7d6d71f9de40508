#ifndef MIRAGE_CORE_EVAL_NAVIGATION_FEED_H_
#define MIRAGE_CORE_EVAL_NAVIGATION_FEED_H_

#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_format.h"
#include "core/eval/closed_loop.h"
#include "core/navigation/navigator.h"
#include "core/planning/planner.h"
#include "core/sim/episode.h"

namespace mirage::eval {

// The robot side of a closed-loop run, shared by the in-loop and the over-a-link runs: each
// observation goes through the navigator and becomes the PlanInput in the robot frame (the
// episode's layout, goal and path transformed, the measured velocity); answers are counted into
// the run's record.
class NavigationFeed {
 public:
  NavigationFeed(const sim::BarnWorld& world, const ClosedLoopConfig& config,
                 const geometry::LidarSpec& lidar, RunRecord* record)
      : config_(config), lidar_(lidar), navigator_(config.navigator), record_(record) {
    navigator_.SetGoal(world.goal);
    input_.scan.layout = lidar;
    input_.max_speed = config.max_speed;
  }

  // One cycle's input (its state is the caller's to set); counts the navigator's status.
  planning::PlanInput& Update(const sim::Observation& obs) {
    ++record_->cycles;
    const navigation::NavigationStatus& nav =
        navigator_.Update(obs.t, obs.pose, lidar_, obs.ranges.data());
    if (nav.stuck) {
      ++record_->stuck_cycles;
      if (!was_stuck_) ++record_->stuck_events;
    }
    was_stuck_ = nav.stuck;
    if (!nav.has_path) ++record_->no_path_cycles;
    // World (= odometry) frame -> robot base frame at the time of the scan.
    input_.scan.ranges.assign(obs.ranges.begin(), obs.ranges.end());
    input_.goal = obs.pose.InverseTransform(obs.goal);
    input_.velocity = obs.velocity;
    if (config_.global_path && nav.has_path) {
      input_.global_path = nav.path;  // the navigator gives it in the robot frame already
    } else {
      input_.global_path.clear();
    }
    return input_;
  }

  // An answer that is not a finite command becomes an error.
  static void CheckFinite(absl::StatusOr<planning::PlanOutput>* output) {
    if (output->ok() && !(std::isfinite((*output)->cmd.v) && std::isfinite((*output)->cmd.w))) {
      *output = absl::InternalError(
          absl::StrFormat("non-finite command (%g, %g)", (*output)->cmd.v, (*output)->cmd.w));
    }
  }

  // Counts an answer: its mode, or its error (the first one kept with its time).
  void Count(const absl::StatusOr<planning::PlanOutput>& output, double t) {
    if (!output.ok()) {
      if (record_->plan_errors++ == 0) {
        record_->first_error = absl::StrFormat("t = %.2f s: %s", t, output.status().ToString());
      }
      return;
    }
    const int mode = static_cast<int>(output->mode);
    if (mode >= 0 && mode < kModeCount) ++record_->mode_counts[mode];
  }

  // Wall time of one planner call, kept for the run's compute percentiles.
  template <typename Fn>
  auto Timed(Fn&& fn) {
    const auto start = std::chrono::steady_clock::now();
    auto result = fn();
    const auto end = std::chrono::steady_clock::now();
    compute_us_.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    return result;
  }
  std::vector<double>* compute_us() { return &compute_us_; }
  planning::PlanInput& input() { return input_; }

 private:
  const ClosedLoopConfig& config_;
  geometry::LidarSpec lidar_;
  navigation::Navigator navigator_;
  RunRecord* record_;
  planning::PlanInput input_;  // reused: the scan buffer and path keep their capacity
  std::vector<double> compute_us_;
  bool was_stuck_ = false;
};

// Path length and compute percentiles of a finished run.
void FinishRecord(std::vector<double>* compute_us, RunRecord* record);

// The run over a simulated link (config.link.mode != kNone): link_loop.cc.
RunRecord RunOverLink(const sim::BarnWorld& world, const planning::Planner& planner,
                      const ClosedLoopConfig& config, uint64_t seed);

}  // namespace mirage::eval

#endif  // MIRAGE_CORE_EVAL_NAVIGATION_FEED_H_
