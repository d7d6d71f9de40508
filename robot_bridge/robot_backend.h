#ifndef MIRAGE_ROBOT_BRIDGE_ROBOT_BACKEND_H_
#define MIRAGE_ROBOT_BRIDGE_ROBOT_BACKEND_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "core/geometry/pose.h"
#include "core/planning/planner.h"
#include "core/robot/unicycle.h"

namespace mirage::robot_bridge {

// The newest LiDAR scan a robot reported. 'stamp' is on the backend's clock (Now()).
struct ScanReading {
  double stamp = 0.0;
  planning::Scan scan;  // layout (with the sensor's mount on the base) and ranges
};

// The newest odometry: the base's pose in the odometry frame and its measured velocity.
struct OdometryReading {
  double stamp = 0.0;
  geometry::Pose2 pose;
  robot::Twist velocity;
};

// A navigation goal in the odometry frame. 'sequence' grows by one with every new goal, so the
// bridge notices a new goal at the same place.
struct GoalReading {
  uint64_t sequence = 0;
  geometry::Vec2 goal;
};

// A robot the bridge drives: its sensors in, its motors out, and its clock. Implementations:
// the built-in simulator (sim_robot.h) and ROS 1 topics (ros_robot.h). Called from the bridge's
// control loop thread only (implementations may have threads of their own behind it).
class RobotBackend {
 public:
  virtual ~RobotBackend() = default;

  virtual std::string Name() const = 0;

  // Seconds on the robot's clock: monotonic; the simulator's time for the simulator.
  virtual double Now() = 0;
  // Returns once Now() >= t: a real robot (or a real-time simulator) sleeps until then while
  // its sensors keep arriving; a simulator running faster than real time advances its physics
  // to 't' with the last command. Cancelled when the robot shut down (ROS master gone, the
  // process asked to stop); the loop then ends.
  virtual absl::Status WaitUntil(double t) = 0;

  virtual std::optional<ScanReading> LatestScan() = 0;
  virtual std::optional<OdometryReading> LatestOdometry() = 0;
  // The newest goal, if one was given (the simulator's is its world's goal).
  virtual std::optional<GoalReading> LatestGoal() = 0;

  // The velocity command to hold until the next one (robot base frame).
  virtual void SendCommand(const robot::Twist& cmd) = 0;
  // The same command, reaching the motors at robot time 'at' (>= Now()), the one before held
  // until then: a simulated network's answer in front of a simulated robot. A real robot's
  // command takes effect as it is sent, so by default this is SendCommand.
  virtual void SendCommandAt(const robot::Twist& cmd, double at) {
    static_cast<void>(at);
    SendCommand(cmd);
  }
  // The goal of 'sequence' was reached (ROS: published on the goal-reached topic).
  virtual void ReportGoalReached(uint64_t sequence) = 0;

  // True when the robot's run is over on its own terms (the simulator: success, collision or
  // timeout); a real robot never finishes.
  virtual bool Finished() const { return false; }
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_ROBOT_BACKEND_H_
