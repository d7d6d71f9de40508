#ifndef MIRAGE_CORE_HALLUCINATION_RANGE_SAMPLER_H_
#define MIRAGE_CORE_HALLUCINATION_RANGE_SAMPLER_H_

#include <vector>

#include "absl/status/status.h"
#include "core/common/rng.h"
#include "core/geometry/lidar_spec.h"
#include "core/robot/unicycle.h"

namespace mirage::hallucination {

// How HLSD augmentation draws scans between the per-beam min and max ranges.
// Beams are split into runs of min_run_beams..max_run_beams neighbours. A run is left free
// (every beam reads its max) with probability free_probability; otherwise it is one obstacle
// surface whose range goes linearly from one random value to another across the run, clamped
// into each beam's [lower, max], so neighbouring beams see similar ranges. The lower bound adds a
// safety clearance: beams within clearance_cone_rad of the direction of motion keep obstacles at
// least |v| * clearance_time_s from the sensor.
struct SamplerConfig {
  int min_run_beams = 8;
  int max_run_beams = 80;
  double free_probability = 0.35;
  double clearance_time_s = 1.0;
  double clearance_cone_rad = M_PI / 3.0;

  absl::Status Validate() const;
};

// Draws augmented scans for one sample. Holds the per-beam bounds; reuse one per thread.
class RangeSampler {
 public:
  RangeSampler(const geometry::LidarSpec& lidar, const SamplerConfig& config);

  // Sets the bounds for the next draws: lower = max(min, clearance) but never above max.
  void SetBounds(const float* min_range, const float* max_range, robot::Twist velocity);
  // One scan of lidar.beams ranges into 'out', each within [lower_i, max_i] of the bounds.
  void Sample(common::Rng& rng, float* out) const;

  const std::vector<float>& lower() const { return lower_; }
  const std::vector<float>& upper() const { return upper_; }

 private:
  geometry::LidarSpec lidar_;
  SamplerConfig config_;
  std::vector<double> beam_angle_;  // robot frame
  std::vector<float> lower_, upper_;
};

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_RANGE_SAMPLER_H_
