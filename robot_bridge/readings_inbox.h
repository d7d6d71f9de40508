#ifndef MIRAGE_ROBOT_BRIDGE_READINGS_INBOX_H_
#define MIRAGE_ROBOT_BRIDGE_READINGS_INBOX_H_

#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <utility>

#include "core/geometry/pose.h"
#include "robot_bridge/robot_backend.h"

namespace mirage::robot_bridge {

// What a topic backend (ROS 1, ROS 2) received and sent, for logs and tests.
struct BackendStats {
  int64_t scans = 0;
  int64_t odometry = 0;
  int64_t goals = 0;
  int64_t duplicate_goals = 0;  // ROS 2: the same goal from another of its goal readers
  int64_t dropped_scans = 0;
  int64_t dropped_odometry = 0;
  int64_t dropped_goals = 0;
  int64_t commands = 0;
  int64_t goals_reported = 0;
};

// The newest readings of a topic backend, between its receive thread (Put*, Count*) and the
// control loop (Latest*, GoalToReport), and its counts. 'GoalMessage' is the goal as it came,
// kept so that goal_reached can echo it. Thread-safe.
template <typename GoalMessage>
class ReadingsInbox {
 public:
  // A converted scan that arrived at 'stamp': swapped in, so *scan gets the previous buffer back
  // (no allocation per scan).
  void PutScan(double stamp, planning::Scan* scan) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!scan_) scan_.emplace();
    scan_->stamp = stamp;
    std::swap(scan_->scan, *scan);
    ++stats_.scans;
  }
  void PutOdometry(const OdometryReading& odometry) {
    std::lock_guard<std::mutex> lock(mutex_);
    odometry_ = odometry;
    ++stats_.odometry;
  }
  // A valid goal at 'xy', 'message' kept for goal_reached: its sequence number.
  uint64_t PutGoal(const geometry::Vec2& xy, GoalMessage message) {
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t sequence = ++goal_sequence_;
    goal_ = GoalReading{sequence, xy};
    recent_goals_.emplace_back(sequence, std::move(message));
    if (recent_goals_.size() > kRecentGoals) recent_goals_.pop_front();
    ++stats_.goals;
    return sequence;
  }
  void Count(int64_t BackendStats::*counter) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(stats_.*counter);
  }

  std::optional<ScanReading> LatestScan() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return scan_;
  }
  std::optional<OdometryReading> LatestOdometry() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return odometry_;
  }
  std::optional<GoalReading> LatestGoal() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return goal_;
  }

  // Whether the goal of 'sequence' is to be reported reached, once per goal.
  enum class Report {
    kPublish,  // *message is the goal as it came (counted as reported)
    kAlready,  // reported already, or older than one reported: nothing to do
    kUnknown,  // not among the 8 newest goals, or never received
  };
  Report GoalToReport(uint64_t sequence, GoalMessage* message) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (sequence <= last_reported_) return Report::kAlready;
    for (const auto& [seq, goal] : recent_goals_) {
      if (seq != sequence) continue;
      *message = goal;
      last_reported_ = sequence;
      ++stats_.goals_reported;
      return Report::kPublish;
    }
    return Report::kUnknown;
  }

  BackendStats stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }

 private:
  static constexpr size_t kRecentGoals = 8;  // goals GoalToReport can still name

  mutable std::mutex mutex_;  // guards everything below
  std::optional<ScanReading> scan_;
  std::optional<OdometryReading> odometry_;
  std::optional<GoalReading> goal_;
  uint64_t goal_sequence_ = 0;
  std::deque<std::pair<uint64_t, GoalMessage>> recent_goals_;
  uint64_t last_reported_ = 0;
  BackendStats stats_;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_READINGS_INBOX_H_
