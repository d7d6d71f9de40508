#include "core/planning/safety_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/planning/scan_resampler.h"

namespace mirage::planning {
namespace {

// atan2 to about 1e-5 rad (a minimax polynomial on [0, 1] and octant folding): the check only
// needs the beam index, and beams are 6.5e-3 rad apart.
inline float FastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0f) return 0.0f;
  const float a = mn / mx;
  const float s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0.0f) r = 3.14159274f - r;
  if (y < 0.0f) r = -r;
  return r;
}

}  // namespace

absl::Status SafetyConfig::Validate() const {
  if (rollouts < 1 || rollouts > 1000 || steps < 1 || steps > 1000) {
    return absl::InvalidArgumentError("safety check rollouts and steps must be in [1, 1000]");
  }
  if (!(std::isfinite(step_s) && step_s > 0.0 && step_s <= 1.0)) {
    return absl::InvalidArgumentError("safety check step_s must be in (0, 1] seconds");
  }
  if (!(v_noise >= 0.0 && std::isfinite(v_noise) && w_noise >= 0.0 && std::isfinite(w_noise))) {
    return absl::InvalidArgumentError("safety check noise must be finite and >= 0");
  }
  if (absl::Status s = footprint.Validate(); !s.ok()) return s;
  if (points_per_side < 2 || points_per_side > 100) {
    return absl::InvalidArgumentError("safety check points_per_side must be in [2, 100]");
  }
  if (!(max_collision_probability >= 0.0 && max_collision_probability < 1.0)) {
    return absl::InvalidArgumentError("safety check max_collision_probability must be in [0, 1)");
  }
  if (!(slow_factor > 0.0 && slow_factor < 1.0)) {
    return absl::InvalidArgumentError("safety check slow_factor must be in (0, 1)");
  }
  // Positive: MakeSafe slows a command by slow_factor until it is safe or below min_speed, and
  // with 0 a command that no speed makes safe would be slowed for ever.
  if (!(std::isfinite(min_speed) && min_speed > 0.0)) {
    return absl::InvalidArgumentError("safety check min_speed must be positive (m/s)");
  }
  return absl::OkStatus();
}

std::vector<geometry::Vec2> OutlinePoints(const geometry::Footprint& footprint, int per_side) {
  const double hl = footprint.HalfLength(), hw = footprint.HalfWidth();
  const double cx = footprint.centre_offset_x;
  const geometry::Vec2 corners[4] = {{cx + hl, hw}, {cx - hl, hw}, {cx - hl, -hw}, {cx + hl, -hw}};
  std::vector<geometry::Vec2> points;
  for (int side = 0; side < 4; ++side) {
    const geometry::Vec2 a = corners[side], b = corners[(side + 1) % 4];
    for (int k = 0; k < per_side - 1; ++k) {  // the next side adds b
      points.push_back(a + (b - a) * (static_cast<double>(k) / (per_side - 1)));
    }
  }
  return points;
}

SafetyCheck::SafetyCheck(const SafetyConfig& config, const Scan& scan)
    : config_(config),
      scan_(scan),
      outline_(OutlinePoints(config.footprint, config.points_per_side)),
      ranges_(scan.ranges.size()) {
  for (int i = 0; i < scan.layout.beams; ++i) ranges_[i] = EffectiveRange(scan, i);
}

bool SafetyCheck::Collides(const geometry::Pose2& pose) const {
  const geometry::LidarSpec& layout = scan_.layout;
  // Robot-frame pose -> sensor frame, applied to each outline point.
  const geometry::Pose2 in_sensor = layout.mount.Inverse().Compose(pose);
  const float c = static_cast<float>(std::cos(in_sensor.yaw));
  const float s = static_cast<float>(std::sin(in_sensor.yaw));
  const auto tx = static_cast<float>(in_sensor.x), ty = static_cast<float>(in_sensor.y);
  const auto a0 = static_cast<float>(layout.angle_min);
  const float inv = layout.beams == 1 ? 0.0f : static_cast<float>(1.0 / layout.angle_increment);
  const int last = layout.beams - 1;
  for (const geometry::Vec2& p : outline_) {
    const auto px = static_cast<float>(p.x), py = static_cast<float>(p.y);
    const float x = tx + c * px - s * py;
    const float y = ty + s * px + c * py;
    float rel = FastAtan2(y, x) - a0;
    if (rel < 0.0f) rel += 6.28318531f;
    const int b = static_cast<int>(rel * inv + 0.5f);
    if (b > last) continue;  // outside the field of view: unknown
    const float d = std::sqrt(x * x + y * y);
    const int lo = std::max(b - 1, 0), hi = std::min(b + 1, last);
    for (int k = lo; k <= hi; ++k) {
      if (d >= ranges_[k]) return true;
    }
  }
  return false;
}

double SafetyCheck::CollisionProbability(robot::Twist cmd, uint64_t seed) const {
  common::Rng rng(seed);
  int hits = 0;
  for (int r = 0; r < config_.rollouts; ++r) {
    // Rollout 0 is the command itself; the others are perturbed.
    robot::Twist t = cmd;
    if (r > 0) {
      t.v += config_.v_noise * rng.Normal();
      t.w += config_.w_noise * rng.Normal();
    }
    geometry::Pose2 pose;
    for (int k = 0; k < config_.steps; ++k) {
      pose = robot::Integrate(pose, t, config_.step_s);
      if (Collides(pose)) {
        ++hits;
        break;
      }
    }
  }
  return static_cast<double>(hits) / config_.rollouts;
}

bool SafetyCheck::MakeSafe(robot::Twist* cmd, double* probability, uint64_t seed) const {
  const double max_p = config_.max_collision_probability;
  double p = CollisionProbability(*cmd, seed);
  // A command already slower than min_speed is judged as it is; a faster one may be slowed
  // down, but not below min_speed: stopping is not a way through.
  while (p > max_p && std::abs(cmd->v) * config_.slow_factor >= config_.min_speed) {
    cmd->v *= config_.slow_factor;
    p = CollisionProbability(*cmd, seed);
  }
  *probability = p;
  return p <= max_p;
}

}  // namespace mirage::planning
