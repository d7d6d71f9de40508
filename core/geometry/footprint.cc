#include "core/geometry/footprint.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::geometry {

OrientedBox Footprint::At(const Pose2& pose) const {
  OrientedBox box;
  box.cos_yaw = std::cos(pose.yaw);
  box.sin_yaw = std::sin(pose.yaw);
  box.centre = {pose.x + box.cos_yaw * centre_offset_x, pose.y + box.sin_yaw * centre_offset_x};
  box.half_length = HalfLength();
  box.half_width = HalfWidth();
  return box;
}

absl::Status Footprint::Validate() const {
  if (!(std::isfinite(length) && length > 0.0 && std::isfinite(width) && width > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("footprint length and width must be positive, got ", length, " x ", width));
  }
  if (!(std::isfinite(padding) && padding >= 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("footprint padding must be >= 0, got ", padding));
  }
  if (!std::isfinite(centre_offset_x)) {
    return absl::InvalidArgumentError("footprint centre_offset_x must be finite");
  }
  return absl::OkStatus();
}

}  // namespace mirage::geometry
