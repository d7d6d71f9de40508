#include "core/hallucination/trajectory_hallucination.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "core/common/rng.h"

namespace mirage::hallucination {
namespace {

// The constant (v, w) that drives the unicycle from 'a' to 'b' in 'dt' seconds (the inverse of
// robot::Integrate for turns below pi): w from the heading change, v from the chord and the
// arc it subtends, negative when the chord points backwards.
robot::Twist ArcBetween(const geometry::Pose2& a, const geometry::Pose2& b, double dt) {
  const geometry::Vec2 d = a.InverseTransform(b.Position());
  const double turn = geometry::NormalizeAngle(b.yaw - a.yaw);
  const double half = 0.5 * turn;
  const double chord = d.Norm();
  const double arc = std::abs(half) > 1e-9 ? chord * half / std::sin(half) : chord;
  const double along = d.x * std::cos(half) + d.y * std::sin(half);
  return {(along >= 0.0 ? arc : -arc) / dt, turn / dt};
}

}  // namespace

data::RecordedRun RunFromCommands(const std::vector<robot::Twist>& commands, double dt) {
  data::RecordedRun run;
  run.dataset = "trajectory";
  run.rate_hz = 1.0 / dt;
  run.records.reserve(commands.size() + 1);
  geometry::Pose2 pose;
  for (size_t k = 0; k < commands.size(); ++k) {
    run.records.push_back({static_cast<double>(k) * dt, pose, commands[k], commands[k]});
    pose = robot::Integrate(pose, commands[k], dt);
  }
  const robot::Twist last = commands.empty() ? robot::Twist{} : commands.back();
  run.records.push_back({static_cast<double>(commands.size()) * dt, pose, last, last});
  return run;
}

data::RecordedRun RunFromPoses(const std::vector<geometry::Pose2>& poses,
                               const std::vector<robot::Twist>& velocities, double dt) {
  data::RecordedRun run;
  run.dataset = "trajectory";
  run.rate_hz = 1.0 / dt;
  run.records.resize(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    robot::Twist velocity;
    if (!velocities.empty()) {
      velocity = velocities[k];
    } else if (k + 1 < poses.size()) {
      velocity = ArcBetween(poses[k], poses[k + 1], dt);
    } else if (k > 0) {
      velocity = run.records[k - 1].velocity;
    }
    run.records[k] = {static_cast<double>(k) * dt, poses[k], velocity, velocity};
  }
  return run;
}

absl::StatusOr<std::vector<size_t>> SelectConfigurations(const data::RecordedRun& run,
                                                         const PlanConfig& plan,
                                                         int max_configurations) {
  // Records with a full horizon after them form a prefix [0, count): find its end by bisection
  // (each probe cuts one plan, so this costs O(log n) plans, not n).
  auto full = [&](size_t i) { return ExtractPlan(run, i, plan).has_value(); };
  size_t count = 0;
  if (!run.records.empty() && full(0)) {
    size_t lo = 0, hi = run.records.size();  // full(lo), !full(hi)
    while (hi - lo > 1) {
      const size_t mid = lo + (hi - lo) / 2;
      (full(mid) ? lo : hi) = mid;
    }
    count = lo + 1;
  }
  if (count == 0) {
    const double duration = run.records.empty() ? 0.0 : run.records.back().t;
    double length = 0.0;
    for (size_t k = 1; k < run.records.size(); ++k) {
      length += (run.records[k].pose.Position() - run.records[k - 1].pose.Position()).Norm();
    }
    return absl::InvalidArgumentError(
        absl::StrCat("trajectory: ", run.records.size(), " poses covering ", duration, " s and ",
                     length, " m are shorter than one plan horizon (", plan.horizon_s, " s or ",
                     plan.horizon_length_m, " m of travel after a configuration)"));
  }
  const size_t wanted = static_cast<size_t>(std::max(max_configurations, 1));
  std::vector<size_t> indices;
  if (count <= wanted) {
    for (size_t i = 0; i < count; ++i) indices.push_back(i);
    return indices;
  }
  // Evenly spread, first and last included; distinct because count > wanted.
  for (size_t j = 0; j < wanted; ++j) {
    indices.push_back(wanted == 1 ? 0 : (j * (count - 1) + (wanted - 1) / 2) / (wanted - 1));
  }
  return indices;
}

absl::Status HallucinateConfigurations(const data::RecordedRun& run,
                                       const std::vector<size_t>& indices,
                                       const HallucinationConfig& config, int samples,
                                       uint64_t seed, const ConfigurationVisitor& visit) {
  Hallucinator hallucinator(config);
  const bool minimal = config.technique == data::Technique::kMinimal;
  const size_t beams = static_cast<size_t>(config.lidar.beams);
  ConfigurationHallucination c;
  for (size_t index : indices) {
    std::optional<Plan> plan = ExtractPlan(run, index, config.plan);
    if (!plan) continue;
    c.index = index;
    c.pose = run.records[index].pose;
    c.plan = std::move(*plan);
    c.local_goal = LocalGoal(c.plan, config.local_goal_distance_m);
    c.samples.clear();
    if (!minimal) {
      hallucinator.MostConstrained(c.plan, &c.scan);
    } else {
      hallucinator.Minimal(c.plan, &c.scan);
      if (samples > 0) {
        c.samples.resize(beams * static_cast<size_t>(samples));
        common::Rng rng(common::Rng::DeriveSeed(seed, index));
        hallucinator.SampleScans(c.scan, c.plan.velocity, samples, rng, c.samples.data());
      }
    }
    if (absl::Status s = visit(c); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace mirage::hallucination
