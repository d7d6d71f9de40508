#ifndef MIRAGE_TESTS_ROBOT_BRIDGE_ROS_TEST_SUPPORT_H_
#define MIRAGE_TESTS_ROBOT_BRIDGE_ROS_TEST_SUPPORT_H_

// Helpers of the ROS tests (run by ros_robot_test.sh against a real master).

#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "robot_bridge/ros/ros_robot.h"

namespace mirage::robot_bridge {

inline constexpr char kNode[] = "mirage_ros_robot_test";

// Polls 'done' every 10 ms for up to 'timeout_s' seconds.
template <typename F>
bool WaitFor(F done, double timeout_s = 10.0) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(int(timeout_s * 1000));
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// Absolute topic names under 'ns'.
inline RosRobotOptions Topics(const std::string& ns) {
  RosRobotOptions o;
  o.scan_topic = ns + "/scan";
  o.odom_topic = ns + "/odom";
  o.goal_topic = ns + "/move_base_simple/goal";
  o.cmd_vel_topic = ns + "/cmd_vel";
  o.goal_reached_topic = ns + "/goal_reached";
  return o;
}

// Messages of one topic, as they arrive.
template <typename M>
struct Inbox {
  void On(const typename M::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    messages.push_back(*msg);
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return messages.size();
  }
  M back() {
    std::lock_guard<std::mutex> lock(mutex);
    return messages.back();
  }
  std::vector<M> all() {
    std::lock_guard<std::mutex> lock(mutex);
    return messages;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex);
    messages.clear();
  }
  std::mutex mutex;
  std::vector<M> messages;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_TESTS_ROBOT_BRIDGE_ROS_TEST_SUPPORT_H_
