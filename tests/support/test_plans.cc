#include "tests/support/test_plans.h"

#include <cmath>

namespace mirage::testing {

std::vector<geometry::Pose2> DrivePoses(const std::vector<DriveSegment>& segments, double dt) {
  std::vector<geometry::Pose2> poses{geometry::Pose2{}};
  for (const DriveSegment& s : segments) {
    const int steps = static_cast<int>(std::lround(s.duration / dt));
    for (int k = 0; k < steps; ++k) poses.push_back(robot::Integrate(poses.back(), s.twist, dt));
  }
  return poses;
}

data::RecordedRun DriveRun(const std::vector<DriveSegment>& segments, double dt) {
  data::RecordedRun run;
  run.dataset = "test";
  run.rate_hz = 1.0 / dt;
  geometry::Pose2 pose;
  double t = 0.0;
  for (const DriveSegment& s : segments) {
    const int steps = static_cast<int>(std::lround(s.duration / dt));
    for (int k = 0; k < steps; ++k) {
      run.records.push_back({t, pose, s.twist, s.twist});
      pose = robot::Integrate(pose, s.twist, dt);
      t += dt;
    }
  }
  run.records.push_back({t, pose, segments.back().twist, segments.back().twist});
  return run;
}

hallucination::Plan DrivePlan(const std::vector<DriveSegment>& segments,
                              const hallucination::PlanConfig& config) {
  return hallucination::PlanFromPoses(DrivePoses(segments), config);
}

std::vector<DriveSegment> RandomArcs(common::Rng& rng, double length, double min_radius,
                                     double max_turn) {
  const int arcs = static_cast<int>(rng.UniformInt(2, 4));
  std::vector<DriveSegment> segments;
  const double v = 0.4;
  for (int i = 0; i < arcs; ++i) {
    const double arc_length = length / arcs;
    // Curvature up to 1/min_radius, limited so the arc bends at most max_turn.
    const double kappa_max = std::min(1.0 / min_radius, max_turn / arc_length);
    const double kappa = rng.Uniform(-kappa_max, kappa_max);
    segments.push_back({{v, v * kappa}, arc_length / v});
  }
  return segments;
}

}  // namespace mirage::testing
