#ifndef MIRAGE_CORE_PLANNING_HLSD_PLANNER_H_
#define MIRAGE_CORE_PLANNING_HLSD_PLANNER_H_

#include <memory>

#include "absl/status/status.h"
#include "core/nn/model.h"
#include "core/planning/planner.h"
#include "core/planning/planner_state.h"
#include "core/planning/recovery.h"
#include "core/planning/safety_check.h"

namespace mirage::planning {

// HLSD "sober" deployment: the real scan (resampled to the model's beams) and the local goal
// go straight into the network. The optional safety layer adds the collision check (slow
// down) and recovery of the LfH pipeline; without it the network's command is returned as is
// (clamped to max_speed).
struct HlsdConfig {
  bool safety = false;
  double max_speed = 2.0;            // m/s cap on the network's v
  double local_goal_distance = 1.5;  // m along the global path (or towards the goal)
  double goal_tolerance = 0.25;      // m: goal reached
  SafetyConfig check;
  RecoveryConfig recovery;

  absl::Status Validate() const;
};

class HlsdPlanner : public Planner {
 public:
  // 'model' must be valid and 'config' too.
  HlsdPlanner(std::shared_ptr<const nn::Model> model, const HlsdConfig& config);

  absl::StatusOr<PlanOutput> Plan(const PlanInput& input) const override;
  const PlannerInfo& info() const override { return info_; }

 private:
  std::shared_ptr<const nn::Model> model_;
  nn::PredictorWeights weights_;
  HlsdConfig config_;
  PlannerInfo info_;
  StateOwner state_owner_;  // the states this planner writes and accepts
};

}  // namespace mirage::planning

#endif  // MIRAGE_CORE_PLANNING_HLSD_PLANNER_H_
