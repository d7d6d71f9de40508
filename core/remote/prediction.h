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
// kMaxSegmentBeams beams. 'scan' must be valid (ValidatePlanInput); the layout is kept, but
// for a scan of more than kMaxMovedBeams beams (see ScanMover).
inline constexpr double kSurfaceGap = 0.15;  // metres
inline constexpr int kMaxSegmentBeams = 32;
planning::Scan MoveScan(const planning::Scan& scan, const geometry::Pose2& pose);

// MoveScan for one scan and many poses (a horizon's steps): the returns, which of them lie on
// one surface and the beams' directions are worked out once. A scan of more than
// kMaxMovedBeams beams is first binned into kMaxMovedBeams beams over the same field of view,
// each reading the nearest return of its bin (at the bin's centre: within a bin's width, at
// most 2 pi / 4096 rad, of where it was; never farther away), and moves in that layout: a moved
// scan's work, and the planners' on it, is then that of a few thousand beams however large the
// request's scan (a horizon moves one per step). Scans of real sensors (720, 1081, 1440
// beams) are moved as they are.
inline constexpr int kMaxMovedBeams = 4096;
class ScanMover {
 public:
  // 'scan' must be valid (ValidatePlanInput).
  explicit ScanMover(const planning::Scan& scan);
  planning::Scan Move(const geometry::Pose2& pose) const;

 private:
  void Init(const planning::Scan& scan);  // 'scan' of at most kMaxMovedBeams beams

  geometry::LidarSpec layout_;
  std::vector<geometry::Vec2> base_;  // each beam's return in the base frame
  std::vector<char> hit_;             // the beam has a return
  std::vector<char> linked_;          // beams i and i + 1 lie on one surface
  std::vector<double> cos_, sin_;     // beam directions, sensor frame
};

// 'input' as seen from the predicted state: the scan moved (MoveScan, by 'mover' when given: one
// made from input.scan), the goal and the path in the new frame, the velocity replaced by the
// predicted one. Goals and path points are first brought within kFarPoint metres (their
// direction kept exactly), so no coordinate overflows. A path of more than kMaxMovedPathPoints
// points keeps that many, spread evenly by index from its first point to its last: a path's
// cost to every planner (DWA measures each rollout against it) is then bounded per step of a
// horizon, and a dense path (10000 points 0.4 mm apart) keeps its shape.
inline constexpr double kFarPoint = 1e6;  // metres
inline constexpr int kMaxMovedPathPoints = 1000;
planning::PlanInput MoveInput(const planning::PlanInput& input, const PredictedState& state,
                              const ScanMover* mover = nullptr);

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_PREDICTION_H_
