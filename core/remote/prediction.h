#ifndef MIRAGE_CORE_REMOTE_PREDICTION_H_
#define MIRAGE_CORE_REMOTE_PREDICTION_H_

#include <vector>

#include "core/geometry/pose.h"
#include "core/planning/planner.h"
#include "core/remote/timed_command.h"
#include "core/robot/unicycle.h"

namespace mirage::remote {

// Where the robot will be: its pose relative to the base frame at the scan (the frame of a
// PlanInput) and its velocity.
struct PredictedState {
  geometry::Pose2 pose;
  robot::Twist velocity;
};

// Rolls the robot forward from the scan's frame at measured velocity 'velocity' through
// 'commands', each followed for its duration within 'limits' (the velocity moves towards the
// command within the acceleration limits, then the robot follows the arc of the new velocity,
// in slices of at most kPredictionSlice seconds) - the model of the kinematic simulator, so a
// robot driven by the same commands ends where this says.
inline constexpr double kPredictionSlice = 0.005;  // seconds
PredictedState Predict(robot::Twist velocity, const std::vector<TimedCommand>& commands,
                       const robot::Limits& limits);
// The same from 'start' (a state already predicted).
PredictedState PredictFrom(const PredictedState& start, const std::vector<TimedCommand>& commands,
                           const robot::Limits& limits);

// 'scan' (taken at the identity pose) as the sensor would see it from the robot at 'pose':
// every return becomes a point, moves into the new sensor frame and falls into its beam (the
// nearest point per beam wins); between two neighbouring returns on one surface (points less
// than kSurfaceGap apart) the beams they span in the new frame get the surface's range too, so
// moving towards a wall leaves no holes in it. Beams that see nothing of the old scan (no return
// there, an occlusion edge, the part of the field of view that was behind the sensor) read no
// return (+inf). A point nearer than range_min reads range_min (kept as an obstacle), one past
// range_max no return. The work is bounded by the beam count: a surface segment fills at most
// kMaxSegmentBeams beams. 'scan' must be valid (ValidatePlanInput); the layout is kept.
inline constexpr double kSurfaceGap = 0.15;  // metres
inline constexpr int kMaxSegmentBeams = 32;
planning::Scan MoveScan(const planning::Scan& scan, const geometry::Pose2& pose);

// MoveScan for one scan and many poses (a horizon's steps): the returns, which of them lie on
// one surface and the beams' directions are worked out once.
class ScanMover {
 public:
  // 'scan' must be valid (ValidatePlanInput).
  explicit ScanMover(const planning::Scan& scan);
  planning::Scan Move(const geometry::Pose2& pose) const;

 private:
  geometry::LidarSpec layout_;
  std::vector<geometry::Vec2> base_;  // each beam's return in the base frame
  std::vector<char> hit_;             // the beam has a return
  std::vector<char> linked_;          // beams i and i + 1 lie on one surface
  std::vector<double> cos_, sin_;     // beam directions, sensor frame
};

// 'input' as seen from the predicted state: the scan moved (MoveScan, by 'mover' when given: one
// made from input.scan), the goal and the path in the new frame, the velocity replaced by the
// predicted one. Goals and path points are first brought within kFarPoint metres (their
// direction kept exactly), so no coordinate overflows.
inline constexpr double kFarPoint = 1e6;  // metres
planning::PlanInput MoveInput(const planning::PlanInput& input, const PredictedState& state,
                              const ScanMover* mover = nullptr);

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_PREDICTION_H_
