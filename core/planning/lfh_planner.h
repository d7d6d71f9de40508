#ifndef MIRAGE_CORE_PLANNING_LFH_PLANNER_H_
#define MIRAGE_CORE_PLANNING_LFH_PLANNER_H_

#include <memory>

#include "absl/status/status.h"
#include "core/hallucination/hallucination_config.h"
#include "core/navigation/grid_planner.h"
#include "core/navigation/occupancy_grid.h"
#include "core/nn/model.h"
#include "core/planning/planner.h"
#include "core/planning/planner_state.h"
#include "core/planning/recovery.h"
#include "core/planning/safety_check.h"

namespace mirage::planning {

// The LfH deployment pipeline (docs/deployment.md, "LfH"), every component switchable.
struct LfhConfig {
  // 1. Path: the request's global path, or (plan_locally) A* on a grid built from the scan.
  bool plan_locally = true;
  navigation::GridConfig local_grid{0.05, 120};  // 6 m x 6 m around the robot
  navigation::GridPlannerConfig local_planner;
  int smoothing_window = 19;  // Savitzky-Golay over path points 0.05 m apart; 0: off
  int smoothing_order = 3;
  double local_goal_distance = 1.5;
  // 2. Runtime hallucination of the most constrained corridor along the path.
  bool hallucinate = true;
  hallucination::HallucinationConfig hallucination;  // lidar is the model's
  // 3. Turn in place.
  bool turn_in_place = true;
  double turn_enter = 1.0471975512;  // rad (pi / 3)
  double turn_exit = 0.1745329252;   // rad (pi / 18)
  double turn_lookahead = 0.75;      // m: the path direction is towards the point this far
  double turn_gain = 2.0;            // w = gain * direction error, clamped to turn_speed
  double turn_speed = 1.57;
  // 4. Speed: the network's v times speed_scale, capped at max_speed, then modulated down by
  // the collision check against the real scan.
  bool speed_modulation = true;
  double speed_scale = 1.5;
  double max_speed = 1.0;
  SafetyConfig check;
  // 5. Recovery.
  bool recovery_enabled = true;
  RecoveryConfig recovery;
  double goal_tolerance = 0.25;

  absl::Status Validate() const;
};

// The pipeline as a Planner ("lfh"). Each cycle: the path ahead (the request's, or planned on
// a grid from the scan), resampled every 0.05 m and smoothed; the local goal on it; the most
// constrained corridor along the first horizon_length_m of it rendered into the model's beams;
// the network's command; then turn in place, speed scaling and modulation, and recovery.
class LfhPlanner : public Planner {
 public:
  // 'model' (a most-constrained model) and 'config' must be valid.
  LfhPlanner(std::shared_ptr<const nn::Model> model, const LfhConfig& config);

  absl::StatusOr<PlanOutput> Plan(const PlanInput& input) const override;
  const PlannerInfo& info() const override { return info_; }

 private:
  std::shared_ptr<const nn::Model> model_;
  nn::PredictorWeights weights_;
  LfhConfig config_;
  PlannerInfo info_;
  uint64_t id_;             // keys this planner's per-thread scratch
  StateOwner state_owner_;  // the states this planner writes and accepts
};

}  // namespace mirage::planning

#endif  // MIRAGE_CORE_PLANNING_LFH_PLANNER_H_
