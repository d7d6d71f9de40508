#ifndef MIRAGE_TESTS_SUPPORT_TEST_PLANS_H_
#define MIRAGE_TESTS_SUPPORT_TEST_PLANS_H_

#include <vector>

#include "core/common/rng.h"
#include "core/data/recorded_run.h"
#include "core/hallucination/plan_window.h"
#include "core/robot/unicycle.h"

namespace mirage::testing {

// A constant (v, w) held for 'duration' seconds.
struct DriveSegment {
  robot::Twist twist;
  double duration = 0.0;
};

// Poses of an exact unicycle driving the segments from the origin, one every 'dt' seconds
// (the first pose is the origin).
std::vector<geometry::Pose2> DrivePoses(const std::vector<DriveSegment>& segments,
                                        double dt = 0.02);

// A recorded run of the segments at 1/dt Hz: poses, velocity = command = the segment's twist.
data::RecordedRun DriveRun(const std::vector<DriveSegment>& segments, double dt = 0.02);

// Plans built with PlanFromPoses from DrivePoses (default plan spacing).
hallucination::Plan DrivePlan(const std::vector<DriveSegment>& segments,
                              const hallucination::PlanConfig& config = {});

// A random smooth forward plan of about 'length' metres: 2 to 4 arcs whose turning radius is at
// least 'min_radius', each bending at most 'max_turn' radians.
std::vector<DriveSegment> RandomArcs(common::Rng& rng, double length, double min_radius,
                                     double max_turn);

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_TEST_PLANS_H_
