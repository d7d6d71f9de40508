#ifndef MIRAGE_CORE_GEOMETRY_FOOTPRINT_H_
#define MIRAGE_CORE_GEOMETRY_FOOTPRINT_H_

#include "absl/status/status.h"
#include "core/geometry/pose.h"
#include "core/geometry/shapes.h"

namespace mirage::geometry {

// The robot's rectangular footprint in its base frame (x forward, y left), metres.
// 'padding' is added on every side. 'centre_offset_x' moves the rectangle's centre forward of
// the base origin (0 for a Jackal, whose base origin is its geometric centre).
struct Footprint {
  double length = 0.508;
  double width = 0.430;
  double padding = 0.0;
  double centre_offset_x = 0.0;

  double HalfLength() const { return 0.5 * length + padding; }
  double HalfWidth() const { return 0.5 * width + padding; }
  // The footprint placed at a robot pose (world frame).
  OrientedBox At(const Pose2& pose) const;
  // InvalidArgument unless the sizes are finite and positive and padding is >= 0.
  absl::Status Validate() const;
};

}  // namespace mirage::geometry

#endif  // MIRAGE_CORE_GEOMETRY_FOOTPRINT_H_
