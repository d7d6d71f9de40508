#include "core/hallucination/hallucination_config.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace mirage::hallucination {

absl::Status HallucinationConfig::Validate() const {
  for (absl::Status s : {lidar.Validate(), footprint.Validate(), plan.Validate(),
                         minimal.Validate(), sampler.Validate()}) {
    if (!s.ok()) return s;
  }
  if (technique != data::Technique::kMostConstrained && technique != data::Technique::kMinimal) {
    return absl::InvalidArgumentError("unknown hallucination technique");
  }
  if (!footprint.At(geometry::Pose2{}).Contains(lidar.mount.Position())) {
    return absl::InvalidArgumentError(
        absl::StrCat("the LiDAR mount (", lidar.mount.x, ", ", lidar.mount.y,
                     ") must lie inside the footprint: beams start inside the swept footprint"));
  }
  if (flip && !lidar.IsMirrorSymmetric(1e-6)) {
    return absl::InvalidArgumentError(
        "flip augmentation needs a LiDAR layout symmetric about the robot's x axis "
        "(angle_min = -angle_max, mount y = 0 and yaw = 0); set flip: false");
  }
  if (sample_stride < 1 || sample_stride > 10000) {
    return absl::InvalidArgumentError(
        absl::StrCat("sample_stride must be in [1, 10000], got ", sample_stride));
  }
  if (scans_per_sample < 1 || scans_per_sample > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("scans_per_sample must be in [1, 1000], got ", scans_per_sample));
  }
  if (!(local_goal_distance_m > 0.0 && std::isfinite(local_goal_distance_m))) {
    return absl::InvalidArgumentError("local_goal_distance_m must be positive");
  }
  return absl::OkStatus();
}

std::string HallucinationConfig::Describe() const {
  return absl::StrFormat(
      "technique=%s lidar=%d beams [%g, +%g x i] range %g..%g mount (%g,%g,%g) "
      "footprint=%gx%g pad %g offset %g plan horizon %gs/%gm spacing %gm/%grad "
      "minimal span %gm stride %gm straight %gm point %gm multiscale %d "
      "sampler runs %d..%d free %g clearance %gs cone %grad "
      "stride=%d scans=%d flip=%d goal=%gm",
      data::TechniqueName(technique), lidar.beams, lidar.angle_min, lidar.angle_increment,
      lidar.range_min, lidar.range_max, lidar.mount.x, lidar.mount.y, lidar.mount.yaw,
      footprint.length, footprint.width, footprint.padding, footprint.centre_offset_x,
      plan.horizon_s, plan.horizon_length_m, plan.pose_spacing_m, plan.yaw_spacing_rad,
      minimal.triple_half_span_m, minimal.triple_stride_m, minimal.straight_tolerance_m,
      minimal.point_radius_m, minimal.multiscale ? 1 : 0, sampler.min_run_beams,
      sampler.max_run_beams, sampler.free_probability, sampler.clearance_time_s,
      sampler.clearance_cone_rad, sample_stride, scans_per_sample, flip ? 1 : 0,
      local_goal_distance_m);
}

}  // namespace mirage::hallucination
