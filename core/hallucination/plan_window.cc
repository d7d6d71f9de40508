#include "core/hallucination/plan_window.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::hallucination {
namespace {

using geometry::Pose2;
using geometry::Vec2;

// Appends 'pose' if it is far enough from the last kept pose (or 'force').
void Keep(const Pose2& pose, const PlanConfig& config, bool force, Plan* plan) {
  const Pose2& last = plan->poses.back();
  const double step = (pose.Position() - last.Position()).Norm();
  const double turn = std::abs(geometry::NormalizeAngle(pose.yaw - last.yaw));
  if (force ? (step > 1e-9 || turn > 1e-9)
            : (step >= config.pose_spacing_m || turn >= config.yaw_spacing_rad)) {
    plan->poses.push_back(pose);
    plan->arc_length.push_back(plan->arc_length.back() + step);
  }
}

}  // namespace

absl::Status PlanConfig::Validate() const {
  if (!(horizon_s > 0.0 && horizon_length_m > 0.0 && pose_spacing_m > 0.0 &&
        yaw_spacing_rad > 0.0 && std::isfinite(horizon_s) && std::isfinite(horizon_length_m) &&
        pose_spacing_m <= 0.5 && yaw_spacing_rad <= 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "plan needs positive horizon_s, horizon_length_m, pose_spacing_m (<= 0.5) and "
        "yaw_spacing_rad (<= 1), got ",
        horizon_s, ", ", horizon_length_m, ", ", pose_spacing_m, ", ", yaw_spacing_rad));
  }
  return absl::OkStatus();
}

Vec2 Plan::PositionAt(double s) const {
  if (poses.empty()) return {};
  if (s <= 0.0) return poses.front().Position();
  if (s >= Length()) return poses.back().Position();
  const auto it = std::upper_bound(arc_length.begin(), arc_length.end(), s);
  const size_t i = static_cast<size_t>(it - arc_length.begin());  // arc_length[i-1] <= s < [i]
  const double span = arc_length[i] - arc_length[i - 1];
  const double u = span > 0.0 ? (s - arc_length[i - 1]) / span : 0.0;
  const Vec2 a = poses[i - 1].Position(), b = poses[i].Position();
  return a + (b - a) * u;
}

std::optional<Plan> ExtractPlan(const data::RecordedRun& run, size_t index,
                                const PlanConfig& config) {
  if (index >= run.records.size()) return std::nullopt;
  const data::RunRecord& start = run.records[index];
  // Records in the frame of c_t; the rotation is computed once, not per record.
  const double c = std::cos(start.pose.yaw), s = std::sin(start.pose.yaw);
  auto to_local = [&](const Pose2& p) {
    const double dx = p.x - start.pose.x, dy = p.y - start.pose.y;
    return Pose2{c * dx + s * dy, -s * dx + c * dy,
                 geometry::NormalizeAngle(p.yaw - start.pose.yaw)};
  };
  Plan plan;
  plan.poses.push_back(Pose2{});
  plan.arc_length.push_back(0.0);
  plan.velocity = start.velocity;
  plan.action = start.command;
  double travelled = 0.0;
  Pose2 previous{};
  for (size_t k = index + 1; k < run.records.size(); ++k) {
    const Pose2 local = to_local(run.records[k].pose);
    travelled += (local.Position() - previous.Position()).Norm();
    previous = local;
    const bool done = travelled >= config.horizon_length_m ||
                      run.records[k].t - start.t >= config.horizon_s - 1e-9;
    Keep(local, config, done, &plan);
    if (done) return plan;
  }
  return std::nullopt;
}

Plan PlanFromPoses(const std::vector<Pose2>& poses, const PlanConfig& config) {
  Plan plan;
  if (poses.empty()) return plan;
  plan.poses.push_back(poses.front());
  plan.arc_length.push_back(0.0);
  for (size_t k = 1; k < poses.size(); ++k) Keep(poses[k], config, k + 1 == poses.size(), &plan);
  return plan;
}

Vec2 LocalGoal(const Plan& plan, double distance) {
  const double d2 = distance * distance;
  for (const Pose2& p : plan.poses) {
    if (p.x * p.x + p.y * p.y > d2) return p.Position() * (1.0 / p.Position().Norm());
  }
  const Pose2& last = plan.poses.back();
  const double n = last.Position().Norm();
  if (n > 1e-3) return last.Position() * (1.0 / n);
  return {std::cos(last.yaw), std::sin(last.yaw)};
}

}  // namespace mirage::hallucination
