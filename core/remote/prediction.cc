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

// The beams strictly inside the new-frame angles ('theta_a', 'theta_b') of the surface segment
// a-b get the range at which their ray (direction table 'cos', 'sin') meets the segment.
void FillSegment(const geometry::LidarSpec& layout, geometry::Vec2 a, double theta_a,
                 geometry::Vec2 b, double theta_b, const double* cos, const double* sin,
                 std::vector<float>* out) {
  const double span = geometry::NormalizeAngle(theta_b - theta_a);
  if (std::abs(span) >= 0.5 * M_PI) return;  // the segment passes by the sensor: no surface
  const double fa = FractionalBeam(layout, theta_a);
  const double fb = fa + span / layout.angle_increment;
  const double first = std::floor(std::min(fa, fb)) + 1.0;
  const double last = std::ceil(std::max(fa, fb)) - 1.0;
  if (last < first || last - first + 1.0 > kMaxSegmentBeams) return;
  const geometry::Vec2 e = b - a;
  for (double j = std::max(first, 0.0); j <= last && j < layout.beams; j += 1.0) {
    const auto i = static_cast<size_t>(j);
    const geometry::Vec2 d{cos[i], sin[i]};
    const double denom = d.Cross(e);
    if (std::abs(denom) < 1e-12) continue;
    const double t = a.Cross(e) / denom;  // the ray t * d meets a + s * e
    if (t > 0.0) Deposit(layout, static_cast<long>(j), t, out);
  }
}

// 'scan' (more than kMaxMovedBeams beams) as kMaxMovedBeams beams over the same field of view:
// beam k reads the nearest return of the input beams [k * n / bins, (k + 1) * n / bins) - at
// the bin's centre, so within a bin's width of where it was - or no return when they have
// none.
planning::Scan Binned(const planning::Scan& scan) {
  const geometry::LidarSpec& in = scan.layout;
  planning::Scan out{in, std::vector<float>(static_cast<size_t>(kMaxMovedBeams), kNoReturn)};
  out.layout.beams = kMaxMovedBeams;
  out.layout.angle_increment = in.angle_increment * in.beams / kMaxMovedBeams;
  out.layout.angle_min = in.angle_min + 0.5 * (out.layout.angle_increment - in.angle_increment);
  if (out.layout.angle_min > kTwoPi) out.layout.angle_min -= kTwoPi;  // the same directions
  const size_t n = scan.ranges.size();
  for (size_t k = 0; k < out.ranges.size(); ++k) {
    float& nearest = out.ranges[k];
    for (size_t i = k * n / out.ranges.size(); i < (k + 1) * n / out.ranges.size(); ++i) {
      const double r = scan.ranges[i];
      if (r >= in.range_min && r <= in.range_max) nearest = std::min(nearest, scan.ranges[i]);
    }
  }
  return out;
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

ScanMover::ScanMover(const planning::Scan& scan) {
  if (scan.layout.beams > kMaxMovedBeams) {
    Init(Binned(scan));
  } else {
    Init(scan);
  }
}

void ScanMover::Init(const planning::Scan& scan) {
  layout_ = scan.layout;
  const size_t n = scan.ranges.size();
  base_.assign(n, geometry::Vec2{});
  hit_.assign(n, 0);
  linked_.assign(n, 0);
  cos_.resize(n);
  sin_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double a = layout_.BeamAngle(static_cast<int>(i));
    cos_[i] = std::cos(a);
    sin_[i] = std::sin(a);
    const double r = scan.ranges[i];
    if (!(r >= layout_.range_min && r <= layout_.range_max)) continue;  // no return
    base_[i] = layout_.mount.Transform({r * cos_[i], r * sin_[i]});
    hit_[i] = 1;
  }
  for (size_t i = 0; i + 1 < base_.size(); ++i) {
    linked_[i] = hit_[i] && hit_[i + 1] && (base_[i + 1] - base_[i]).Norm() < kSurfaceGap;
  }
}

planning::Scan ScanMover::Move(const geometry::Pose2& pose) const {
  planning::Scan out{layout_, std::vector<float>(static_cast<size_t>(layout_.beams), kNoReturn)};
  const geometry::Pose2 sensor = pose.Compose(layout_.mount);
  std::vector<geometry::Vec2> moved(base_.size());  // returns, new sensor frame
  std::vector<double> theta(base_.size());          // and their directions
  for (size_t i = 0; i < base_.size(); ++i) {
    if (!hit_[i]) continue;
    moved[i] = sensor.InverseTransform(base_[i]);
    theta[i] = std::atan2(moved[i].y, moved[i].x);
    const double beam = std::round(FractionalBeam(layout_, theta[i]));
    Deposit(layout_, static_cast<long>(beam), moved[i].Norm(), &out.ranges);
  }
  for (size_t i = 0; i + 1 < base_.size(); ++i) {
    if (linked_[i]) {
      FillSegment(layout_, moved[i], theta[i], moved[i + 1], theta[i + 1], cos_.data(), sin_.data(),
                  &out.ranges);
    }
  }
  return out;
}

planning::Scan MoveScan(const planning::Scan& scan, const geometry::Pose2& pose) {
  return ScanMover(scan).Move(pose);
}

planning::PlanInput MoveInput(const planning::PlanInput& input, const PredictedState& state,
                              const ScanMover* mover) {
  planning::PlanInput out;
  out.scan = mover != nullptr ? mover->Move(state.pose) : MoveScan(input.scan, state.pose);
  out.goal = state.pose.InverseTransform(geometry::ClampNorm(input.goal, kFarPoint));
  out.velocity = state.velocity;
  // A long path keeps kMaxMovedPathPoints of its points, spread evenly by index from its first
  // to its last (a dense path keeps its shape; a horizon moves it once per step).
  const size_t n = input.global_path.size();
  const size_t keep = std::min(n, static_cast<size_t>(kMaxMovedPathPoints));
  out.global_path.reserve(keep);
  for (size_t j = 0; j < keep; ++j) {
    const size_t i = keep < n ? j * (n - 1) / (keep - 1) : j;
    const geometry::Vec2 p = geometry::ClampNorm(input.global_path[i], kFarPoint);
    out.global_path.push_back(state.pose.InverseTransform(p));
  }
  out.max_speed = input.max_speed;
  out.state = input.state;
  return out;
}

}  // namespace mirage::remote
