#ifndef MIRAGE_CORE_PLANNING_LOCAL_GOAL_H_
#define MIRAGE_CORE_PLANNING_LOCAL_GOAL_H_

#include <vector>

#include "core/geometry/pose.h"

namespace mirage::planning {

// How far the planners look, metres from the robot. Every finite goal and path point is valid
// input, but nothing a planner does reaches past a few metres (the local goal, the look-ahead,
// the hallucinated corridor, the local grid, DWA's rollouts), so a goal farther than this is
// planned for as the point at this distance in its direction (WithinReach), and a path ends
// where it first leaves the reach (PathAhead). The command is then the one for a goal 1 km
// away in the same direction, and no arithmetic downstream sees a coordinate larger than
// this: squares of request values cannot overflow, and no loop or allocation grows with a
// distance.
inline constexpr double kPlanningReach = 1000.0;

// 'p' (robot frame) within the planning reach: itself, or the point at kPlanningReach in its
// direction (computed without overflow for every finite 'p').
inline geometry::Vec2 WithinReach(geometry::Vec2 p) {
  return geometry::ClampNorm(p, kPlanningReach);
}

// The part of a global path (robot frame) still ahead: from the point nearest the robot on,
// each point WithinReach, up to and including the first point at or beyond the reach.
std::vector<geometry::Vec2> PathAhead(const std::vector<geometry::Vec2>& path);

// The index of the local goal on 'path' (already trimmed by PathAhead): its first point farther
// than 'distance' from the robot, or its last point when none is. 0 for an empty path.
size_t LocalGoalIndex(const std::vector<geometry::Vec2>& path, double distance);

// The local goal the policies steer for, as a unit vector in the robot frame: towards
// path[LocalGoalIndex(path, distance)]; 'goal' when the path is empty; straight ahead when that
// point is at the robot. 'path' and 'goal' must be within the reach (PathAhead, WithinReach).
geometry::Vec2 LocalGoalDirection(const std::vector<geometry::Vec2>& path, geometry::Vec2 goal,
                                  double distance);

}  // namespace mirage::planning

#endif  // MIRAGE_CORE_PLANNING_LOCAL_GOAL_H_
