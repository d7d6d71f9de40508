#ifndef MIRAGE_CORE_PLANNING_SAFETY_CHECK_H_
#define MIRAGE_CORE_PLANNING_SAFETY_CHECK_H_

#include <vector>

#include "absl/status/status.h"
#include "core/common/rng.h"
#include "core/geometry/footprint.h"
#include "core/planning/planner.h"
#include "core/robot/unicycle.h"

namespace mirage::planning {

// The MPC-style collision check of the LfH deployment (docs/deployment.md): the candidate
// (v, w) is perturbed by Gaussian noise 'rollouts' times, each perturbed command is rolled
// forward on the unicycle for steps x step_s seconds, and the footprint's outline points are
// tested against the real scan by beam: a point collides when it lies at or beyond the range
// its beam (or a neighbour within the footprint's angular width) returned, i.e. behind or on
// an obstacle surface. Points outside the scan's field of view are unknown and pass.
struct SafetyConfig {
  int rollouts = 16;
  int steps = 10;
  double step_s = 0.05;   // 0.5 s look-ahead
  double v_noise = 0.05;  // m/s, standard deviation
  double w_noise = 0.1;   // rad/s
  // The checked outline: the Jackal in plan view, chassis and wheels (0.458 x 0.416 m; the
  // authors checked the chassis, 0.42 x 0.33), plus 2 cm.
  geometry::Footprint footprint{0.458, 0.416, 0.02, 0.0};
  int points_per_side = 10;
  double max_collision_probability = 0.1;  // a command above this is slowed down
  double slow_factor = 0.8;                // each slow-down step multiplies v by this
  double min_speed = 0.05;                 // below this the command is not safe at all

  absl::Status Validate() const;
};

// Footprint outline points in the robot frame (points_per_side per side, corners included).
std::vector<geometry::Vec2> OutlinePoints(const geometry::Footprint& footprint, int per_side);

// Tests commands against one scan. Holds the scan's points; build one per cycle.
class SafetyCheck {
 public:
  // 'scan' must be valid (ValidatePlanInput).
  SafetyCheck(const SafetyConfig& config, const Scan& scan);

  // True when the footprint at 'pose' (robot frame at the scan) touches the scan.
  bool Collides(const geometry::Pose2& pose) const;
  // Fraction of noisy rollouts of 'cmd' from 'velocity' that collide (seeded by 'seed').
  double CollisionProbability(robot::Twist cmd, uint64_t seed) const;
  // 'cmd' with v scaled down by slow_factor steps (never below min_speed) until its collision
  // probability is at most max_collision_probability; 'probability' receives the final
  // estimate. false when no such speed is safe (a command slower than min_speed is only
  // checked as it is).
  bool MakeSafe(robot::Twist* cmd, double* probability, uint64_t seed) const;
  const SafetyConfig& config() const { return config_; }

 private:
  SafetyConfig config_;
  const Scan& scan_;
  std::vector<geometry::Vec2> outline_;
  std::vector<float> ranges_;  // sanitised copy: no return -> +inf
};

}  // namespace mirage::planning

#endif  // MIRAGE_CORE_PLANNING_SAFETY_CHECK_H_
