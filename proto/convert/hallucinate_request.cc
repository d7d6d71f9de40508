#include "proto/convert/hallucinate_request.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace mirage::proto_convert {
namespace {

using absl::InvalidArgumentError;

bool Finite(const v1::Pose2D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.yaw());
}

absl::Status CheckTwist(const v1::Twist2D& t, const char* field, int i) {
  if (!std::isfinite(t.v()) || !std::isfinite(t.w())) {
    return InvalidArgumentError(absl::StrCat("trajectory.", field, "[", i, "] is not finite"));
  }
  if (std::abs(t.v()) > kMaxTrajectorySpeed || std::abs(t.w()) > kMaxTrajectorySpeed) {
    return InvalidArgumentError(absl::StrCat("trajectory.", field, "[", i, "] (", t.v(), ", ",
                                             t.w(), ") is beyond ", kMaxTrajectorySpeed,
                                             " m/s or rad/s"));
  }
  return absl::OkStatus();
}

robot::Twist ToTwist(const v1::Twist2D& t) { return {t.v(), t.w()}; }

// The core run for the request's trajectory, every value checked.
absl::StatusOr<data::RecordedRun> ToRun(const v1::HallucinateRequest& request) {
  if (!request.has_trajectory()) return InvalidArgumentError("trajectory is required");
  const v1::Trajectory& t = request.trajectory();
  const int poses = t.poses_size(), commands = t.commands_size();
  if (poses == 0 && commands == 0) {
    return InvalidArgumentError("trajectory needs poses or commands; it has neither");
  }
  if (poses > 0 && commands > 0) {
    return InvalidArgumentError(absl::StrCat("trajectory has both poses (", poses,
                                             ") and commands (", commands, "); send one"));
  }
  if (poses > kMaxTrajectoryPoses || commands > kMaxTrajectoryPoses) {
    return InvalidArgumentError(absl::StrCat("trajectory.", poses > 0 ? "poses" : "commands",
                                             " has ", std::max(poses, commands),
                                             " entries; at most ", kMaxTrajectoryPoses));
  }
  if (!(t.dt() >= kMinTrajectoryDt && t.dt() <= kMaxTrajectoryDt)) {  // also NaN
    return InvalidArgumentError(absl::StrCat("trajectory.dt must be in [", kMinTrajectoryDt, ", ",
                                             kMaxTrajectoryDt, "] s, got ", t.dt()));
  }
  if (commands > 0) {
    if (t.velocities_size() > 0) {
      return InvalidArgumentError(
          "trajectory.velocities go with poses only (commands are also the velocities)");
    }
    std::vector<robot::Twist> twists(static_cast<size_t>(commands));
    for (int i = 0; i < commands; ++i) {
      if (absl::Status s = CheckTwist(t.commands(i), "commands", i); !s.ok()) return s;
      twists[static_cast<size_t>(i)] = ToTwist(t.commands(i));
    }
    return hallucination::RunFromCommands(twists, t.dt());
  }
  if (t.velocities_size() != 0 && t.velocities_size() != poses) {
    return InvalidArgumentError(absl::StrCat("trajectory.velocities has ", t.velocities_size(),
                                             " entries for ", poses,
                                             " poses; send one per pose or none"));
  }
  std::vector<geometry::Pose2> points(static_cast<size_t>(poses));
  for (int i = 0; i < poses; ++i) {
    const v1::Pose2D& p = t.poses(i);
    if (!Finite(p)) {
      return InvalidArgumentError(absl::StrCat("trajectory.poses[", i, "] is not finite"));
    }
    if (std::abs(p.x()) > kMaxTrajectoryCoordinate || std::abs(p.y()) > kMaxTrajectoryCoordinate) {
      return InvalidArgumentError(absl::StrCat("trajectory.poses[", i, "] (", p.x(), ", ", p.y(),
                                               ") is beyond ", kMaxTrajectoryCoordinate,
                                               " m of the origin"));
    }
    points[static_cast<size_t>(i)] = {p.x(), p.y(), p.yaw()};
    // The step from the previous pose, as a speed: the same bound as commands' (found by
    // fuzz/hallucinate_request_fuzzer: one pose 117 km off made a plan whose obstacles took
    // seconds to build, past any deadline, in one configuration).
    if (i > 0) {
      const geometry::Pose2& a = points[static_cast<size_t>(i - 1)];
      const double speed = std::hypot(p.x() - a.x, p.y() - a.y) / t.dt();
      if (!(speed <= kMaxTrajectorySpeed)) {
        return InvalidArgumentError(absl::StrCat("trajectory.poses[", i, "] is ", speed * t.dt(),
                                                 " m from the previous pose in ", t.dt(),
                                                 " s: faster than ", kMaxTrajectorySpeed, " m/s"));
      }
      // The heading's step too, as commands' w is bounded: headings that alternate every pose
      // made each one a plan point (the plan window keeps heading changes), 8000 of them.
      const double turn = std::abs(geometry::NormalizeAngle(p.yaw() - a.yaw)) / t.dt();
      if (!(turn <= kMaxTrajectorySpeed)) {
        return InvalidArgumentError(absl::StrCat(
            "trajectory.poses[", i, "] turns ", turn * t.dt(), " rad from the previous pose in ",
            t.dt(), " s: faster than ", kMaxTrajectorySpeed, " rad/s"));
      }
    }
  }
  std::vector<robot::Twist> velocities(static_cast<size_t>(t.velocities_size()));
  for (int i = 0; i < t.velocities_size(); ++i) {
    if (absl::Status s = CheckTwist(t.velocities(i), "velocities", i); !s.ok()) return s;
    velocities[static_cast<size_t>(i)] = ToTwist(t.velocities(i));
  }
  return hallucination::RunFromPoses(points, velocities, t.dt());
}

// The request's LiDAR layout over 'lidar' (the default), checked field by field.
absl::Status ApplyLidar(const v1::LidarLayout& l, const geometry::Footprint& footprint,
                        geometry::LidarSpec* lidar) {
  if (l.beams() < 1 || l.beams() > kMaxHallucinateBeams) {
    return InvalidArgumentError(
        absl::StrCat("lidar.beams must be in [1, ", kMaxHallucinateBeams, "], got ", l.beams()));
  }
  if (!std::isfinite(l.angle_min()) || std::abs(l.angle_min()) > 2.0 * M_PI) {
    return InvalidArgumentError(
        absl::StrCat("lidar.angle_min must be finite and within 2 pi, got ", l.angle_min()));
  }
  if (!(l.angle_increment() > 0.0 && std::isfinite(l.angle_increment()))) {
    return InvalidArgumentError(
        absl::StrCat("lidar.angle_increment must be positive, got ", l.angle_increment()));
  }
  if ((l.beams() - 1) * l.angle_increment() > 2.0 * M_PI + 1e-9) {
    return InvalidArgumentError(absl::StrCat("lidar.angle_increment ", l.angle_increment(), " x (",
                                             l.beams(), " beams - 1) covers more than 2 pi"));
  }
  if (!(l.range_min() >= 0.0 && std::isfinite(l.range_min()))) {
    return InvalidArgumentError(
        absl::StrCat("lidar.range_min must be finite and >= 0, got ", l.range_min()));
  }
  if (!(l.range_max() > l.range_min() && l.range_max() <= kMaxHallucinateRange)) {
    return InvalidArgumentError(absl::StrCat("lidar.range_max must be in (range_min, ",
                                             kMaxHallucinateRange, "] m, got ", l.range_max(),
                                             " with range_min ", l.range_min()));
  }
  geometry::Pose2 mount;
  if (l.has_sensor_pose()) {
    if (!Finite(l.sensor_pose())) {
      return InvalidArgumentError("lidar.sensor_pose is not finite");
    }
    mount = {l.sensor_pose().x(), l.sensor_pose().y(), l.sensor_pose().yaw()};
  }
  if (!footprint.At(geometry::Pose2{}).Contains(mount.Position())) {
    return InvalidArgumentError(absl::StrCat("lidar.sensor_pose (", mount.x, ", ", mount.y,
                                             ") must lie inside the robot footprint"));
  }
  *lidar = {l.beams(), l.angle_min(), l.angle_increment(), l.range_min(), l.range_max(), mount};
  if (absl::Status s = lidar->Validate(); !s.ok()) {
    return InvalidArgumentError(absl::StrCat("lidar: ", s.message()));
  }
  return absl::OkStatus();
}

// Encoded size bound of a length-delimited field of 'n' payload bytes (tag + varint + data).
size_t Delimited(size_t n) { return 1 + 5 + n; }

void SetPose(const geometry::Pose2& p, v1::Pose2D* out) {
  out->set_x(p.x);
  out->set_y(p.y);
  out->set_yaw(p.yaw);
}

void SetPoint(geometry::Vec2 p, v1::Point2D* out) {
  out->set_x(p.x);
  out->set_y(p.y);
}

}  // namespace

absl::StatusOr<HallucinateQuery> ToHallucinateQuery(
    const v1::HallucinateRequest& request, const hallucination::HallucinationConfig& defaults,
    const HallucinateLimits& limits) {
  HallucinateQuery q;
  q.config = defaults;
  q.config.flip = false;  // flipping is a training augmentation, not part of the answer
  switch (request.technique()) {
    case v1::TECHNIQUE_MOST_CONSTRAINED:
      q.config.technique = data::Technique::kMostConstrained;
      break;
    case v1::TECHNIQUE_MINIMAL:
      q.config.technique = data::Technique::kMinimal;
      break;
    case v1::TECHNIQUE_UNSPECIFIED:
      return InvalidArgumentError(
          "technique is required: TECHNIQUE_MOST_CONSTRAINED or TECHNIQUE_MINIMAL");
    default:
      return InvalidArgumentError(absl::StrCat("technique ", static_cast<int>(request.technique()),
                                               " is unknown: TECHNIQUE_MOST_CONSTRAINED or "
                                               "TECHNIQUE_MINIMAL"));
  }
  const bool minimal = q.config.technique == data::Technique::kMinimal;
  if (request.samples() < 0 || request.samples() > limits.max_samples) {
    return InvalidArgumentError(
        absl::StrCat("samples must be in [0, ", limits.max_samples, "], got ", request.samples()));
  }
  if (request.samples() > 0 && !minimal) {
    return InvalidArgumentError(
        absl::StrCat("samples (", request.samples(),
                     ") go with TECHNIQUE_MINIMAL only: the most constrained scan is unique"));
  }
  if (request.max_configurations() < 0 ||
      request.max_configurations() > limits.max_configurations) {
    return InvalidArgumentError(
        absl::StrCat("max_configurations must be in [0, ", limits.max_configurations,
                     "] (0: ", limits.max_configurations, "), got ", request.max_configurations()));
  }
  if (request.has_lidar()) {
    if (absl::Status s = ApplyLidar(request.lidar(), q.config.footprint, &q.config.lidar);
        !s.ok()) {
      return s;
    }
  }
  if (absl::Status s = q.config.Validate(); !s.ok()) {
    return InvalidArgumentError(absl::StrCat("hallucination settings: ", s.message()));
  }
  absl::StatusOr<data::RecordedRun> run = ToRun(request);
  if (!run.ok()) return run.status();
  q.trajectory = *std::move(run);
  const int wanted =
      request.max_configurations() > 0 ? request.max_configurations() : limits.max_configurations;
  absl::StatusOr<std::vector<size_t>> indices =
      hallucination::SelectConfigurations(q.trajectory, q.config.plan, wanted);
  if (!indices.ok()) return indices.status();
  q.configurations = *std::move(indices);
  q.samples = request.samples();
  q.seed = request.seed();
  q.include_geometry = request.include_geometry();

  const size_t bytes = EstimateHallucinateResponseBytes(q);
  if (bytes > limits.max_response_bytes) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "the response would take about %d bytes (%d configurations x %d beams x %d scans), over "
        "the server's message limit of %d bytes: ask for fewer configurations "
        "(max_configurations) or samples, or fewer lidar.beams",
        bytes, q.configurations.size(), q.config.lidar.beams, (minimal ? 2 : 1) + q.samples,
        limits.max_response_bytes));
  }
  return q;
}

size_t EstimateHallucinateResponseBytes(const HallucinateQuery& query) {
  const size_t beams = static_cast<size_t>(query.config.lidar.beams);
  const bool minimal = query.config.technique == data::Technique::kMinimal;
  const size_t pose = Delimited(3 * 9), point = Delimited(2 * 9);
  size_t per = pose + Delimited(4 * beams) + point + 1 + 5 + point;  // pose ranges goal index v
  if (minimal) {
    per += Delimited(4 * beams);
    if (query.samples > 0) per += Delimited(4 * beams * static_cast<size_t>(query.samples));
  }
  const size_t header = Delimited(6 + 4 * 9 + pose) + 4 * 9;  // lidar, footprint, radius
  return header + query.configurations.size() * Delimited(per);
}

void ToHallucinateResponseHeader(const hallucination::HallucinationConfig& config,
                                 v1::HallucinateResponse* response) {
  const geometry::LidarSpec& l = config.lidar;
  v1::LidarLayout* out = response->mutable_lidar();
  out->set_beams(l.beams);
  out->set_angle_min(l.angle_min);
  out->set_angle_increment(l.angle_increment);
  out->set_range_min(l.range_min);
  out->set_range_max(l.range_max);
  SetPose(l.mount, out->mutable_sensor_pose());
  response->set_footprint_length(2.0 * config.footprint.HalfLength());
  response->set_footprint_width(2.0 * config.footprint.HalfWidth());
  response->set_footprint_offset_x(config.footprint.centre_offset_x);
  response->set_obstacle_point_radius(config.minimal.point_radius_m);
}

void ToHallucinatedConfiguration(const hallucination::ConfigurationHallucination& c, bool geometry,
                                 v1::HallucinatedConfiguration* out) {
  SetPose(c.pose, out->mutable_pose());
  const std::vector<float>& exit = c.scan.exits.exit;
  out->mutable_ranges()->Assign(exit.begin(), exit.end());
  out->mutable_max_ranges()->Assign(c.scan.max_range.begin(), c.scan.max_range.end());
  out->mutable_samples()->Assign(c.samples.begin(), c.samples.end());
  SetPoint(c.local_goal, out->mutable_local_goal());
  out->set_index(static_cast<uint32_t>(c.index));
  out->mutable_velocity()->set_v(c.plan.velocity.v);
  out->mutable_velocity()->set_w(c.plan.velocity.w);
  if (!geometry) return;
  for (const geometry::Pose2& p : c.plan.poses) SetPose(p, out->add_plan());
  for (const geometry::Segment& wall : c.scan.minimal.walls) {
    SetPoint(wall.a, out->add_wall_points());
    SetPoint(wall.b, out->add_wall_points());
  }
  for (const geometry::Circle& point : c.scan.minimal.points) {
    SetPoint(point.centre, out->add_obstacle_points());
  }
}

absl::StatusOr<HallucinateResult> FromHallucinateResponse(const v1::HallucinateResponse& response) {
  HallucinateResult r;
  const v1::LidarLayout& l = response.lidar();
  r.lidar = {
      l.beams(),           l.angle_min(),
      l.angle_increment(), l.range_min(),
      l.range_max(),       {l.sensor_pose().x(), l.sensor_pose().y(), l.sensor_pose().yaw()}};
  if (absl::Status s = r.lidar.Validate(); !s.ok()) {
    return InvalidArgumentError(absl::StrCat("response lidar: ", s.message()));
  }
  r.footprint.length = response.footprint_length();
  r.footprint.width = response.footprint_width();
  r.footprint.centre_offset_x = response.footprint_offset_x();
  if (absl::Status s = r.footprint.Validate(); !s.ok()) {
    return InvalidArgumentError(absl::StrCat("response footprint: ", s.message()));
  }
  const int beams = r.lidar.beams;
  for (int k = 0; k < response.configurations_size(); ++k) {
    const v1::HallucinatedConfiguration& in = response.configurations(k);
    const std::string where = absl::StrCat("response configuration ", k, ": ");
    if (in.ranges_size() != beams || (in.max_ranges_size() != 0 && in.max_ranges_size() != beams) ||
        in.samples_size() % beams != 0) {
      return InvalidArgumentError(absl::StrCat(
          where, in.ranges_size(), " ranges, ", in.max_ranges_size(), " max ranges and ",
          in.samples_size(), " sample values for ", beams, " beams"));
    }
    if (in.wall_points_size() % 2 != 0) {
      return InvalidArgumentError(absl::StrCat(where, "an odd number of wall points"));
    }
    hallucination::ConfigurationHallucination& c = r.configurations.emplace_back();
    c.index = in.index();
    c.pose = {in.pose().x(), in.pose().y(), in.pose().yaw()};
    c.local_goal = {in.local_goal().x(), in.local_goal().y()};
    c.scan.exits.exit.assign(in.ranges().begin(), in.ranges().end());
    c.scan.max_range.assign(in.max_ranges().begin(), in.max_ranges().end());
    c.samples.assign(in.samples().begin(), in.samples().end());
    c.plan.velocity = c.plan.action = {in.velocity().v(), in.velocity().w()};
    for (const v1::Pose2D& p : in.plan()) {
      const geometry::Pose2 pose{p.x(), p.y(), p.yaw()};
      const double step =
          c.plan.poses.empty() ? 0.0 : (pose.Position() - c.plan.poses.back().Position()).Norm();
      c.plan.arc_length.push_back(c.plan.arc_length.empty() ? 0.0
                                                            : c.plan.arc_length.back() + step);
      c.plan.poses.push_back(pose);
    }
    for (int i = 0; i + 1 < in.wall_points_size(); i += 2) {
      const v1::Point2D &a = in.wall_points(i), &b = in.wall_points(i + 1);
      c.scan.minimal.walls.push_back({{a.x(), a.y()}, {b.x(), b.y()}});
    }
    for (const v1::Point2D& p : in.obstacle_points()) {
      c.scan.minimal.points.push_back({{p.x(), p.y()}, response.obstacle_point_radius()});
    }
  }
  return r;
}

}  // namespace mirage::proto_convert
