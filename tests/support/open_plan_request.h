#ifndef MIRAGE_TESTS_SUPPORT_OPEN_PLAN_REQUEST_H_
#define MIRAGE_TESTS_SUPPORT_OPEN_PLAN_REQUEST_H_

#include <string>

#include "core/geometry/lidar_spec.h"
#include "core/planning/planner.h"
#include "mirage/v1/planner_service.pb.h"
#include "proto/convert/plan_request.h"

namespace mirage::testing {

// A valid Plan request for 'policy' in the open: a 720-beam UST-10LX scan of 3 m everywhere and
// a robot-frame goal 4 m ahead (end-to-end tests that need any good request).
inline v1::PlanRequest OpenPlanRequest(const std::string& policy) {
  planning::PlanInput in;
  in.scan.layout = geometry::LidarSpec::Ust10lx(30.0);
  in.scan.ranges.assign(in.scan.layout.beams, 3.0f);
  in.goal = {4.0, 0.0};
  v1::PlanRequest r;
  proto_convert::ToPlanRequest(policy, in, &r);
  return r;
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_OPEN_PLAN_REQUEST_H_
