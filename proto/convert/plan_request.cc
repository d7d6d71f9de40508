#include "proto/convert/plan_request.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::proto_convert {
namespace {

constexpr int kMaxPathPoints = 10000;

bool Finite(const v1::Pose2D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.yaw());
}

geometry::Pose2 ToPose(const v1::Pose2D& p) { return {p.x(), p.y(), p.yaw()}; }

// Odometry point 'p' in the frame of 'robot', for every pair of finite values: where the
// offset or its rotation is too large for a double (values of opposite sign near 1.8e308), the
// halved offset is brought to 1e300 m in its own direction first. The planners take a goal
// that far as a direction anyway (the planning reach).
geometry::Vec2 ToRobotFrame(const geometry::Pose2& robot, geometry::Vec2 p) {
  const geometry::Vec2 exact = robot.InverseTransform(p);
  if (std::isfinite(exact.x) && std::isfinite(exact.y)) return exact;
  const geometry::Vec2 half =
      geometry::ClampNorm({0.5 * p.x - 0.5 * robot.x, 0.5 * p.y - 0.5 * robot.y}, 1e300);
  return geometry::Pose2{0.0, 0.0, robot.yaw}.InverseTransform(half * 2.0);
}

v1::Mode ToMode(planning::Mode mode) {
  switch (mode) {
    case planning::Mode::kFollow:
      return v1::MODE_FOLLOW;
    case planning::Mode::kTurnInPlace:
      return v1::MODE_TURN_IN_PLACE;
    case planning::Mode::kSlowDown:
      return v1::MODE_SLOW_DOWN;
    case planning::Mode::kRecovery:
      return v1::MODE_RECOVERY;
    case planning::Mode::kGoalReached:
      return v1::MODE_GOAL_REACHED;
  }
  return v1::MODE_UNSPECIFIED;
}

void ToLayout(const geometry::LidarSpec& spec, v1::LidarLayout* out) {
  out->set_beams(spec.beams);
  out->set_angle_min(spec.angle_min);
  out->set_angle_increment(spec.angle_increment);
  out->set_range_min(spec.range_min);
  out->set_range_max(spec.range_max);
  v1::Pose2D* m = out->mutable_sensor_pose();
  m->set_x(spec.mount.x);
  m->set_y(spec.mount.y);
  m->set_yaw(spec.mount.yaw);
}

}  // namespace

absl::StatusOr<planning::PlanInput> ToPlanInput(const v1::PlanRequest& request) {
  planning::PlanInput in;
  if (!request.has_scan()) return absl::InvalidArgumentError("scan is required");
  const v1::LaserScan& scan = request.scan();
  const int beams = scan.ranges_size();
  if (beams == 0) return absl::InvalidArgumentError("scan.ranges is empty");
  geometry::LidarSpec& layout = in.scan.layout;
  layout.beams = beams;
  layout.angle_min = scan.angle_min();
  layout.angle_increment = scan.angle_increment();
  layout.range_min = scan.range_min();
  layout.range_max = scan.range_max();
  if (scan.has_sensor_pose()) {
    if (!Finite(scan.sensor_pose())) {
      return absl::InvalidArgumentError("scan.sensor_pose is not finite");
    }
    layout.mount = ToPose(scan.sensor_pose());
  }
  const double expected_max = static_cast<double>(scan.angle_min()) +
                              (beams - 1) * static_cast<double>(scan.angle_increment());
  const double tolerance =
      std::max(0.5 * std::abs(static_cast<double>(scan.angle_increment())), 1e-6);
  if (!(std::abs(expected_max - scan.angle_max()) <= tolerance)) {
    return absl::InvalidArgumentError(
        absl::StrCat("scan.angle_max is ", scan.angle_max(), " but angle_min + (", beams,
                     " - 1) * angle_increment is ", expected_max,
                     ": the ranges do not match the angles (wrong beam count?)"));
  }
  in.scan.ranges.assign(scan.ranges().begin(), scan.ranges().end());

  geometry::Pose2 robot;  // odometry pose; identity for a robot-frame goal
  switch (request.goal().target_case()) {
    case v1::Goal::kRobotFrame:
      in.goal = {request.goal().robot_frame().x(), request.goal().robot_frame().y()};
      break;
    case v1::Goal::kOdomFrame: {
      const v1::OdomGoal& g = request.goal().odom_frame();
      if (!Finite(g.robot_pose())) {
        return absl::InvalidArgumentError("goal.odom_frame.robot_pose is not finite");
      }
      robot = ToPose(g.robot_pose());
      in.goal = ToRobotFrame(robot, {g.goal().x(), g.goal().y()});
      break;
    }
    case v1::Goal::TARGET_NOT_SET:
      return absl::InvalidArgumentError("goal is required (robot_frame or odom_frame)");
  }
  if (request.global_path().points_size() > kMaxPathPoints) {
    return absl::InvalidArgumentError(absl::StrCat("global_path has ",
                                                   request.global_path().points_size(),
                                                   " points; at most ", kMaxPathPoints));
  }
  in.global_path.reserve(request.global_path().points_size());
  for (const v1::Point2D& p : request.global_path().points()) {
    in.global_path.push_back(ToRobotFrame(robot, {p.x(), p.y()}));
  }
  in.velocity = {request.velocity().v(), request.velocity().w()};
  in.max_speed = request.max_speed();
  in.state = request.planner_state();
  return in;
}

void ToPlanResponse(const planning::PlanOutput& output, const std::string& model_version,
                    v1::PlanResponse* response) {
  response->mutable_cmd()->set_v(output.cmd.v);
  response->mutable_cmd()->set_w(output.cmd.w);
  response->set_mode(ToMode(output.mode));
  v1::Diagnostics* d = response->mutable_diagnostics();
  d->mutable_local_goal()->set_x(output.diagnostics.local_goal.x);
  d->mutable_local_goal()->set_y(output.diagnostics.local_goal.y);
  d->set_collision_probability(output.diagnostics.collision_probability);
  d->set_planned_path(output.diagnostics.planned_path);
  d->set_reason(output.diagnostics.reason);
  response->set_compute_us(output.diagnostics.compute_us);
  response->set_model_version(model_version);
  response->set_planner_state(output.state);
}

void ToPolicy(const planning::PlannerInfo& info, v1::Policy* policy) {
  policy->set_name(info.name);
  policy->set_kind(info.kind);
  policy->set_technique(info.kind == "lfh"    ? v1::TECHNIQUE_MOST_CONSTRAINED
                        : info.kind == "hlsd" ? v1::TECHNIQUE_MINIMAL
                                              : v1::TECHNIQUE_UNSPECIFIED);
  policy->set_model_version(info.version);
  ToLayout(info.lidar, policy->mutable_lidar());
  policy->set_safety(info.safety);
}

void ToLaserScan(const planning::Scan& scan, v1::LaserScan* out) {
  const geometry::LidarSpec& l = scan.layout;
  out->set_angle_min(static_cast<float>(l.angle_min));
  out->set_angle_increment(static_cast<float>(l.angle_increment));
  out->set_angle_max(static_cast<float>(l.angle_min + (l.beams - 1) * l.angle_increment));
  out->set_range_min(static_cast<float>(l.range_min));
  out->set_range_max(static_cast<float>(l.range_max));
  out->mutable_ranges()->Assign(scan.ranges.begin(), scan.ranges.end());
  out->mutable_sensor_pose()->set_x(l.mount.x);
  out->mutable_sensor_pose()->set_y(l.mount.y);
  out->mutable_sensor_pose()->set_yaw(l.mount.yaw);
}

void ToPlanRequest(const std::string& policy, const planning::PlanInput& input,
                   v1::PlanRequest* request) {
  request->set_policy(policy);
  ToLaserScan(input.scan, request->mutable_scan());
  request->mutable_goal()->mutable_robot_frame()->set_x(input.goal.x);
  request->mutable_goal()->mutable_robot_frame()->set_y(input.goal.y);
  request->mutable_velocity()->set_v(input.velocity.v);
  request->mutable_velocity()->set_w(input.velocity.w);
  v1::Path* path = request->mutable_global_path();
  path->clear_points();
  for (const geometry::Vec2& p : input.global_path) {
    v1::Point2D* q = path->add_points();
    q->set_x(p.x);
    q->set_y(p.y);
  }
  request->set_max_speed(input.max_speed);
  request->set_planner_state(input.state);
}

}  // namespace mirage::proto_convert
