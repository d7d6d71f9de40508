#include "robot_bridge/scan_convert.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace mirage::robot_bridge {
namespace {

// How far float32 angles may stray from the double values a driver computed them from: a few
// ulps of a few radians (2.4e-7 each), with room for drivers that accumulate in float.
constexpr double kFloatSlack = 1e-5;
constexpr double kTwoPi = 2.0 * M_PI;

}  // namespace

absl::Status ScanFromFields(const LaserScanFields& msg, const float* ranges, size_t n,
                            const geometry::Pose2& mount, planning::Scan* out) {
  if (n == 0) return absl::InvalidArgumentError("LaserScan has no ranges");
  if (n > 100000) {
    return absl::InvalidArgumentError(absl::StrCat("LaserScan has ", n, " ranges (max 100000)"));
  }
  const double a0 = msg.angle_min;
  const double a1 = msg.angle_max;
  double inc = msg.angle_increment;
  if (!std::isfinite(a0) || !std::isfinite(a1) || !std::isfinite(inc)) {
    return absl::InvalidArgumentError("LaserScan angles must be finite");
  }
  if (n > 1 && inc == 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("LaserScan has ", n, " ranges but angle_increment 0"));
  }
  const double last = static_cast<double>(n - 1);
  // The first and last beam's angles in the message's own order.
  double first_angle = a0;
  double last_angle = a0 + last * inc;
  if (n > 1 && std::abs(last_angle - a1) <= kFloatSlack) {
    last_angle = a1;
    inc = (a1 - a0) / last;
  }
  const bool clockwise = inc < 0.0;
  if (clockwise) {
    std::swap(first_angle, last_angle);
    inc = -inc;
  }
  if (n > 1 && inc * last > kTwoPi && inc * last <= kTwoPi + kFloatSlack) {
    inc = kTwoPi / last;  // a full circle that float rounding stretched past 2 pi
  }

  geometry::LidarSpec& layout = out->layout;
  layout.beams = static_cast<int>(n);
  layout.angle_min = first_angle;
  layout.angle_increment = inc;
  layout.range_min = msg.range_min;
  layout.range_max = msg.range_max;
  layout.mount = mount;
  if (absl::Status s = layout.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("LaserScan layout: ", s.message()));
  }

  const float range_min = msg.range_min;
  const float inf = std::numeric_limits<float>::infinity();
  out->ranges.resize(n);
  for (size_t i = 0; i < n; ++i) {
    float r = ranges[clockwise ? n - 1 - i : i];
    if (std::isnan(r) || (r < 0.0f && std::isfinite(r))) {
      r = inf;  // invalid reading
    } else if (r == -inf) {
      r = range_min;  // too close to measure
    }
    out->ranges[i] = r;
  }
  return absl::OkStatus();
}

absl::Status OdometryFromFields(const OdometryFields& f, geometry::Pose2* pose,
                                robot::Twist* velocity) {
  for (double v : {f.x, f.y, f.qx, f.qy, f.qz, f.qw, f.v, f.w}) {
    if (!std::isfinite(v)) return absl::InvalidArgumentError("Odometry has non-finite values");
  }
  if (f.qx == 0.0 && f.qy == 0.0 && f.qz == 0.0 && f.qw == 0.0) {
    return absl::InvalidArgumentError("Odometry orientation is a zero quaternion");
  }
  *pose = {f.x, f.y, YawFromQuaternion(f.qx, f.qy, f.qz, f.qw)};
  *velocity = {f.v, f.w};
  return absl::OkStatus();
}

double YawFromQuaternion(double x, double y, double z, double w) {
  // Both arguments scale with |q|^2, so q need not be normalised.
  return geometry::NormalizeAngle(std::atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z));
}

bool SameFrame(const std::string& a, const std::string& b) {
  auto strip = [](const std::string& s) { return !s.empty() && s[0] == '/' ? s.substr(1) : s; };
  return strip(a) == strip(b);
}

}  // namespace mirage::robot_bridge
