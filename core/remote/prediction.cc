#include "core/remote/prediction.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mirage::remote {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr float kNoReturn = std::numeric_limits<float>::infinity();

// Fractional beam index of direction 'angle' (sensor frame), in [0, 2 pi / increment).
double FractionalBeam(const geometry::LidarSpec& layout, double angle) {
  double rel = angle - layout.angle_min;
  rel -= kTwoPi * std::floor(rel / kTwoPi);
  // Just below angle_min (within half a beam) is beam 0, not the far end of the circle.
  if (kTwoPi - rel < 0.5 * layout.angle_increment) rel -= kTwoPi;
  return rel / layout.angle_increment;
}

// Keeps the nearer of the beam's reading and 'range' (clipped to the sensor's limits).
void Deposit(const geometry::LidarSpec& layout, long beam, double range, std::vector<float>* out) {
  if (beam < 0 || beam >= layout.beams || range > layout.range_max) return;
  const float r = static_cast<float>(std::max(range, layout.range_min));
  float& slot = (*out)[static_cast<size_t>(beam)];
  slot = std::min(slot, r);
}

// The beams strictly inside the new-frame angles of the surface segment a-b get the range at
// which their ray meets the segment.
void FillSegment(const geometry::LidarSpec& layout, geometry::Vec2 a, geometry::Vec2 b,
                 std::vector<float>* out) {
  const double theta_a = std::atan2(a.y, a.x);
  const double span = geometry::NormalizeAngle(std::atan2(b.y, b.x) - theta_a);
  if (std::abs(span) >= 0.5 * M_PI) return;  // the segment passes by the sensor: no surface
  const double fa = FractionalBeam(layout, theta_a);
  const double fb = fa + span / layout.angle_increment;
  const double first = std::floor(std::min(fa, fb)) + 1.0;
  const double last = std::ceil(std::max(fa, fb)) - 1.0;
  if (last < first || last - first + 1.0 > kMaxSegmentBeams) return;
  const geometry::Vec2 e = b - a;
  for (double j = first; j <= last; j += 1.0) {
    const double theta = layout.BeamAngle(static_cast<int>(j));
    const geometry::Vec2 d{std::cos(theta), std::sin(theta)};
    const double denom = d.Cross(e);
    if (std::abs(denom) < 1e-12) continue;
    const double t = a.Cross(e) / denom;  // the ray t * d meets a + s * e
    if (t > 0.0) Deposit(layout, static_cast<long>(j), t, out);
  }
}

}  // namespace

PredictedState PredictFrom(const PredictedState& start, const std::vector<TimedCommand>& commands,
                           const robot::Limits& limits) {
  PredictedState s = start;
  for (const TimedCommand& c : commands) {
    if (!(c.duration_s > 0.0)) continue;
    const double slices = std::ceil(c.duration_s / kPredictionSlice - 1e-9);
    const int n = std::max(1, static_cast<int>(slices));
    const double dt = c.duration_s / n;
    for (int k = 0; k < n; ++k) {
      s.velocity = limits.Step(s.velocity, c.cmd, dt);
      s.pose = robot::Integrate(s.pose, s.velocity, dt);
    }
  }
  return s;
}

PredictedState Predict(robot::Twist velocity, const std::vector<TimedCommand>& commands,
                       const robot::Limits& limits) {
  return PredictFrom(PredictedState{geometry::Pose2{}, velocity}, commands, limits);
}

planning::Scan MoveScan(const planning::Scan& scan, const geometry::Pose2& pose) {
  const geometry::LidarSpec& layout = scan.layout;
  planning::Scan out{layout, std::vector<float>(static_cast<size_t>(layout.beams), kNoReturn)};
  const geometry::Pose2 sensor = pose.Compose(layout.mount);
  std::vector<geometry::Vec2> base(scan.ranges.size());   // returns, old base frame
  std::vector<geometry::Vec2> moved(scan.ranges.size());  // returns, new sensor frame
  std::vector<char> hit(scan.ranges.size(), 0);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!(r >= layout.range_min && r <= layout.range_max)) continue;  // no return
    const double a = layout.BeamAngle(static_cast<int>(i));
    base[i] = layout.mount.Transform({r * std::cos(a), r * std::sin(a)});
    moved[i] = sensor.InverseTransform(base[i]);
    hit[i] = 1;
    const double beam = std::round(FractionalBeam(layout, std::atan2(moved[i].y, moved[i].x)));
    Deposit(layout, static_cast<long>(beam), moved[i].Norm(), &out.ranges);
  }
  for (size_t i = 0; i + 1 < scan.ranges.size(); ++i) {
    if (hit[i] && hit[i + 1] && (base[i + 1] - base[i]).Norm() < kSurfaceGap) {
      FillSegment(layout, moved[i], moved[i + 1], &out.ranges);
    }
  }
  return out;
}

planning::PlanInput MoveInput(const planning::PlanInput& input, const PredictedState& state) {
  planning::PlanInput out;
  out.scan = MoveScan(input.scan, state.pose);
  out.goal = state.pose.InverseTransform(geometry::ClampNorm(input.goal, kFarPoint));
  out.velocity = state.velocity;
  out.global_path.reserve(input.global_path.size());
  for (const geometry::Vec2& p : input.global_path) {
    out.global_path.push_back(state.pose.InverseTransform(geometry::ClampNorm(p, kFarPoint)));
  }
  out.max_speed = input.max_speed;
  out.state = input.state;
  return out;
}

}  // namespace mirage::remote
