#include "core/geometry/lidar_spec.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::geometry {

bool LidarSpec::IsMirrorSymmetric(double tolerance) const {
  return std::abs(angle_min + AngleMax()) <= tolerance && std::abs(mount.y) <= tolerance &&
         std::abs(mount.yaw) <= tolerance;
}

absl::Status LidarSpec::Validate() const {
  if (beams < 1 || beams > 100000) {
    return absl::InvalidArgumentError(
        absl::StrCat("lidar beams must be in [1, 100000], got ", beams));
  }
  if (!std::isfinite(angle_min) || !std::isfinite(angle_increment) || !(angle_increment > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("lidar angles must be finite with a positive increment, got angle_min ",
                     angle_min, " angle_increment ", angle_increment));
  }
  // No LiDAR resolves finer than a microradian (100000 beams over a full turn are 63 urad
  // apart), and a sensor's first beam is within a turn of its x axis. Beyond those, beam index
  // arithmetic (angle / increment) leaves the range of int: the model_file fuzzer found a model
  // whose layout had an increment of 1e-262 rad. The bounds hold for one beam too (its
  // increment is its width, which the resamplers divide by): a one-beam scan 3e-12 rad wide
  // made the resampler loop for minutes.
  if (angle_increment < kMinAngleIncrement || angle_increment > 2.0 * M_PI + 1e-9) {
    return absl::InvalidArgumentError(absl::StrCat("lidar angle_increment must be in [",
                                                   kMinAngleIncrement, ", 2 pi] rad, got ",
                                                   angle_increment));
  }
  if (std::abs(angle_min) > 2.0 * M_PI + 1e-9) {
    return absl::InvalidArgumentError(
        absl::StrCat("lidar angle_min must be within [-2 pi, 2 pi], got ", angle_min));
  }
  if (angle_increment * (beams - 1) > 2.0 * M_PI + 1e-9) {
    return absl::InvalidArgumentError(
        absl::StrCat("lidar beams cover ", angle_increment * (beams - 1), " rad, over 2 pi"));
  }
  if (!(std::isfinite(range_min) && std::isfinite(range_max) && range_min >= 0.0 &&
        range_max > range_min)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "lidar ranges need 0 <= range_min < range_max, got ", range_min, " .. ", range_max));
  }
  // The mount is a place on the robot: within kMaxMountOffset of its base and a turn of its
  // heading (a yaw of 1e17 rad points every beam the same way in double arithmetic).
  if (!(std::abs(mount.x) <= kMaxMountOffset && std::abs(mount.y) <= kMaxMountOffset &&
        std::abs(mount.yaw) <= 2.0 * M_PI + 1e-9)) {
    return absl::InvalidArgumentError(
        absl::StrCat("lidar mount pose must be finite, within ", kMaxMountOffset,
                     " m of the robot's base and a turn of its heading, got (", mount.x, ", ",
                     mount.y, ", ", mount.yaw, ")"));
  }
  return absl::OkStatus();
}

LidarSpec LidarSpec::Ust10lx(double range_max) {
  LidarSpec spec;
  spec.beams = 720;
  spec.angle_min = -2.35619449;
  spec.angle_increment = 2.0 * 2.35619449 / 719.0;
  spec.range_min = 0.0;
  spec.range_max = range_max;
  return spec;
}

}  // namespace mirage::geometry
