#ifndef MIRAGE_PROTO_CONVERT_PLAN_REQUEST_H_
#define MIRAGE_PROTO_CONVERT_PLAN_REQUEST_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/planning/planner.h"
#include "mirage/v1/planner_service.pb.h"

namespace mirage::proto_convert {

// The core PlanInput for a request: the scan's layout from its sensor_msgs fields (angle_max
// must agree with angle_min + (beams - 1) * angle_increment to within half an increment) and
// sensor_pose; the goal and path in the robot frame (an odom_frame goal and its path are
// transformed with the robot pose). InvalidArgument naming the field for a missing scan or
// goal, an inconsistent angle_max, a non-finite robot pose, or more than 10000 path points.
// Range values are checked by planning::ValidatePlanInput, which every planner runs.
absl::StatusOr<planning::PlanInput> ToPlanInput(const v1::PlanRequest& request);

// The response for a planner's output.
void ToPlanResponse(const planning::PlanOutput& output, const std::string& model_version,
                    v1::PlanResponse* response);

// A policy listing entry for a planner.
void ToPolicy(const planning::PlannerInfo& info, v1::Policy* policy);

// sensor_msgs-style scan fields for a core scan (clients and the robot bridge build requests
// with it).
void ToLaserScan(const planning::Scan& scan, v1::LaserScan* out);

// The request for 'input' under 'policy', the inverse of ToPlanInput: the scan (its layout,
// mount and ranges), the goal and the global path in the robot frame, the velocity, the speed
// cap and the state bytes. Every field of 'request' it covers is overwritten (a reused request
// keeps no old path point). ToPlanInput(ToPlanRequest(in)) is 'in' up to the float32 the wire
// holds the scan's angles and limits in. The one builder the bridge, `mirage plan`,
// `mirage bench` and the tests use.
void ToPlanRequest(const std::string& policy, const planning::PlanInput& input,
                   v1::PlanRequest* request);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_PLAN_REQUEST_H_
