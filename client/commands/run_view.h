#ifndef MIRAGE_CLIENT_COMMANDS_RUN_VIEW_H_
#define MIRAGE_CLIENT_COMMANDS_RUN_VIEW_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/lidar_spec.h"
#include "core/geometry/pose.h"

namespace mirage::client {

// What the robot of an evaluation run saw at one moment: the trajectory point at or just before
// 't' (from `mirage eval`'s trajectories/world_NNN_seed_S.csv), the scan the simulated LiDAR
// reads there in the world (without noise), the world's goal in the robot frame and the
// velocity estimated from the neighbouring trajectory points. For `mirage plan --trajectory`:
// replay one cycle of a recorded run through a server.
struct RunView {
  double t = 0.0;                // the trajectory point's time
  geometry::Pose2 pose;          // world frame
  geometry::LidarSpec lidar;     // the evaluation's LiDAR (UST-10LX, 30 m)
  std::vector<float> ranges;     // one per beam; +inf: no return
  geometry::Vec2 goal_in_robot;  // the world's goal, robot frame
  double v = 0.0, w = 0.0;       // m/s, rad/s
};

// NotFound / InvalidArgument from the files (named) or for a 't' outside the trajectory.
absl::StatusOr<RunView> ViewFromRun(const std::string& world_path, const std::string& walls_path,
                                    const std::string& trajectory_path, double t);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_RUN_VIEW_H_
