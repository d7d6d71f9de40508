#ifndef MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_PEER_PEER_CHECKS_H_
#define MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_PEER_PEER_CHECKS_H_

// What the Fast DDS test peer (ros2_fastdds_peer.cc) checks of the bridge while it plays the
// robot, without DDS: every cmd_vel is a planar robot's command, each goal_reached is for the
// goal last sent (and sends the next), and the timed stops: a zero cmd_vel soon after SIGUSR1
// (--measure-stop) or after the scans stop (--drop-scans-after). Thread-safe: DDS listeners,
// the signal thread and the simulation loop call it concurrently.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace mirage::robot_bridge::ros2_peer {

struct Goal {
  double x = 0.0, y = 0.0;
};

// "X,Y" (metres in the odometry frame) as a goal; InvalidArgument quoting the text otherwise.
absl::StatusOr<Goal> ParseGoal(absl::string_view text);

struct CheckOptions {
  double drop_scans_after_s = -1.0;  // < 0: the scans never stop
  int stop_within_ms = 200;          // a zero cmd_vel this soon after SIGUSR1 (plus the scan
  int scan_timeout_ms = 150;         // timeout after the last scan, for a dropout)
  bool measure_stop = false;
};

class PeerChecks {
 public:
  using Clock = std::chrono::steady_clock;

  // 'goals' in the order they are sent; not empty.
  PeerChecks(const CheckOptions& options, std::vector<Goal> goals);

  // A cmd_vel (its six components) arrived at 'now'.
  void OnCommand(const double linear[3], const double angular[3], Clock::time_point now);
  // The goal to publish first (marks it sent).
  Goal FirstGoal();
  // A goal_reached for (x, y) arrived: the next goal to publish when that was the goal last
  // sent and another follows. One not 'ours' (a latched report of an earlier peer's goal, which
  // a late-joining reader gets by design) is ignored, and printed.
  std::optional<Goal> OnGoalReached(double x, double y, bool ours);
  // SIGUSR1 at 'now' (--measure-stop's t0).
  void OnStopSignal(Clock::time_point now);
  // Every period, before its scan: whether to publish it (false once the dropout began).
  bool ShouldPublishScan(Clock::time_point now);
  // Every period: false once a timed check is decided (it ends the run), or timed out at 5 s.
  bool KeepGoing(Clock::time_point now);
  // After the run: a timed check still open fails unless a signal stopped the run.
  void Finish(bool stopped);

  // 0 or 5 once a timed check ended the run.
  std::optional<int> timed_result() const;
  int check_failures() const;
  // "N cmd_vel (Z zero), G goals reached, C check failures".
  std::string Summary() const;

 private:
  void Fail(const std::string& what);                                  // mutex_ held
  void Decide(bool ok, const std::string& line);                       // mutex_ held
  void CheckCommand(const double linear[3], const double angular[3]);  // mutex_ held

  const CheckOptions options_;
  const std::vector<Goal> goals_;
  mutable std::mutex mutex_;  // guards the rest
  int64_t commands_ = 0, zero_commands_ = 0;
  bool last_command_zero_ = true;  // the newest cmd_vel was a stop
  int check_failures_ = 0;
  int sent_ = -1;     // index of the goal last sent
  int reached_ = -1;  // index of the last goal reached
  std::optional<Clock::time_point> first_command_;
  std::optional<Clock::time_point> stop_signal_;  // --measure-stop's t0
  std::optional<Clock::time_point> last_scan_;
  std::optional<Clock::time_point> dropout_began_;
  std::optional<int> timed_result_;
};

}  // namespace mirage::robot_bridge::ros2_peer

#endif  // MIRAGE_TESTS_ROBOT_BRIDGE_ROS2_PEER_PEER_CHECKS_H_
