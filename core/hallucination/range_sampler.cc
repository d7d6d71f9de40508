#include "core/hallucination/range_sampler.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/geometry/pose.h"

namespace mirage::hallucination {

absl::Status SamplerConfig::Validate() const {
  if (!(min_run_beams >= 1 && max_run_beams >= min_run_beams && free_probability >= 0.0 &&
        free_probability <= 1.0 && clearance_time_s >= 0.0 && std::isfinite(clearance_time_s) &&
        clearance_cone_rad >= 0.0 && clearance_cone_rad <= M_PI)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "sampler needs 1 <= min_run_beams <= max_run_beams, free_probability in [0, 1], "
        "clearance_time_s >= 0 and clearance_cone_rad in [0, pi], got ",
        min_run_beams, ", ", max_run_beams, ", ", free_probability, ", ", clearance_time_s, ", ",
        clearance_cone_rad));
  }
  return absl::OkStatus();
}

RangeSampler::RangeSampler(const geometry::LidarSpec& lidar, const SamplerConfig& config)
    : lidar_(lidar), config_(config) {
  beam_angle_.resize(lidar.beams);
  for (int i = 0; i < lidar.beams; ++i) beam_angle_[i] = lidar.mount.yaw + lidar.BeamAngle(i);
  lower_.resize(lidar.beams);
  upper_.resize(lidar.beams);
}

void RangeSampler::SetBounds(const float* min_range, const float* max_range,
                             robot::Twist velocity) {
  const double speed = std::abs(velocity.v);
  const double heading = velocity.v >= 0.0 ? 0.0 : M_PI;
  const auto clearance = static_cast<float>(speed * config_.clearance_time_s);
  for (int i = 0; i < lidar_.beams; ++i) {
    float lo = min_range[i];
    if (clearance > lo && std::abs(geometry::NormalizeAngle(beam_angle_[i] - heading)) <=
                              config_.clearance_cone_rad) {
      lo = clearance;
    }
    upper_[i] = max_range[i];
    lower_[i] = std::min(lo, max_range[i]);
  }
}

void RangeSampler::Sample(common::Rng& rng, float* out) const {
  const int n = lidar_.beams;
  int i = 0;
  while (i < n) {
    const int run = static_cast<int>(rng.UniformInt(config_.min_run_beams, config_.max_run_beams));
    const int end = std::min(n, i + run);
    if (rng.Bernoulli(config_.free_probability)) {
      for (int k = i; k < end; ++k) out[k] = upper_[k];
    } else {
      float lo = lower_[i], hi = upper_[i];  // the run's lowest lower and highest upper bound
      for (int k = i; k < end; ++k) {
        lo = std::min(lo, lower_[k]);
        hi = std::max(hi, upper_[k]);
      }
      const double r0 = rng.Uniform(lo, hi), r1 = rng.Uniform(lo, hi);
      const double steps = std::max(1, end - i - 1);
      for (int k = i; k < end; ++k) {
        const auto r = static_cast<float>(r0 + (r1 - r0) * (k - i) / steps);
        out[k] = std::clamp(r, lower_[k], upper_[k]);
      }
    }
    i = end;
  }
}

}  // namespace mirage::hallucination
