#ifndef MIRAGE_TESTS_SUPPORT_OPEN_PLAN_REQUEST_H_
#define MIRAGE_TESTS_SUPPORT_OPEN_PLAN_REQUEST_H_

#include <string>

#include "mirage/v1/planner_service.pb.h"

namespace mirage::testing {

// A valid Plan request for 'policy' in the open: a 720-beam UST-10LX scan of 3 m everywhere and
// a robot-frame goal 4 m ahead (end-to-end tests that need any good request).
inline v1::PlanRequest OpenPlanRequest(const std::string& policy) {
  v1::PlanRequest r;
  r.set_policy(policy);
  v1::LaserScan* s = r.mutable_scan();
  const float inc = static_cast<float>(2.0 * 2.35619449 / 719.0);
  s->set_angle_min(-2.35619449f);
  s->set_angle_increment(inc);
  s->set_angle_max(-2.35619449f + 719.0f * inc);
  s->set_range_max(30.0f);
  for (int i = 0; i < 720; ++i) s->add_ranges(3.0f);
  r.mutable_goal()->mutable_robot_frame()->set_x(4.0);
  return r;
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_OPEN_PLAN_REQUEST_H_
