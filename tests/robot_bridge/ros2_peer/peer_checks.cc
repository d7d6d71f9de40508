#include "tests/robot_bridge/ros2_peer/peer_checks.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/common/quote.h"

namespace mirage::robot_bridge::ros2_peer {
namespace {

constexpr char kProgram[] = "ros2_fastdds_peer";
// Limits of a planar robot's command, generous for any base the bridge drives (a Jackal tops out
// at 2 m/s, 4 rad/s).
constexpr double kMaxLinear = 2.0;
constexpr double kMaxAngular = 4.0;
// Goals are echoed, not recomputed: a goal_reached carries the goal's own doubles.
constexpr double kSameGoal = 1e-9;
// A timed check gives up this long after its start.
constexpr auto kGiveUp = std::chrono::seconds(5);
constexpr int kPrintedFailures = 10;

void Print(const std::string& line) {
  std::printf("%s: %s\n", kProgram, line.c_str());
  std::fflush(stdout);
}

int64_t Milliseconds(PeerChecks::Clock::duration d) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(d).count();
}

}  // namespace

absl::StatusOr<Goal> ParseGoal(absl::string_view text) {
  const std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  Goal g;
  if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &g.x) || !absl::SimpleAtod(parts[1], &g.y) ||
      !std::isfinite(g.x) || !std::isfinite(g.y)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--goal ", common::QuoteForMessage(text), ": expected X,Y (metres, finite)"));
  }
  return g;
}

PeerChecks::PeerChecks(const CheckOptions& options, std::vector<Goal> goals)
    : options_(options), goals_(std::move(goals)) {}

void PeerChecks::Fail(const std::string& what) {
  ++check_failures_;
  if (check_failures_ <= kPrintedFailures) Print(absl::StrCat("check failed: ", what));
  if (check_failures_ == kPrintedFailures) Print("further check failures are counted, not shown");
}

void PeerChecks::Decide(bool ok, const std::string& line) {
  if (timed_result_.has_value()) return;
  timed_result_ = ok ? 0 : 5;
  Print(line);
}

void PeerChecks::CheckCommand(const double linear[3], const double angular[3]) {
  const std::string n = absl::StrCat("cmd_vel #", commands_, ": ");
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(linear[i]) || !std::isfinite(angular[i])) {
      Fail(absl::StrCat(n, "not finite"));
      return;
    }
  }
  if (std::abs(linear[0]) > kMaxLinear) {
    Fail(absl::StrCat(n, "|linear.x| ", std::abs(linear[0]), " > ", kMaxLinear));
  }
  if (std::abs(angular[2]) > kMaxAngular) {
    Fail(absl::StrCat(n, "|angular.z| ", std::abs(angular[2]), " > ", kMaxAngular));
  }
  // A planar base: only linear.x and angular.z, the rest exactly zero (as TwistMessage sends).
  if (linear[1] != 0.0 || linear[2] != 0.0 || angular[0] != 0.0 || angular[1] != 0.0) {
    Fail(absl::StrCat(n, "linear.y/z or angular.x/y not zero (", linear[1], ", ", linear[2], ", ",
                      angular[0], ", ", angular[1], ")"));
  }
}

void PeerChecks::OnCommand(const double linear[3], const double angular[3], Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++commands_;
  CheckCommand(linear, angular);
  if (!first_command_) first_command_ = now;
  last_command_zero_ = linear[0] == 0.0 && angular[2] == 0.0;
  if (!last_command_zero_) return;
  ++zero_commands_;
  // The first zero after SIGUSR1, or after the scans stopped, decides the timed check.
  if (options_.measure_stop && stop_signal_) {
    const int64_t ms = Milliseconds(now - *stop_signal_);
    Decide(ms <= options_.stop_within_ms,
           absl::StrCat("stop: zero cmd_vel ", ms, " ms after SIGUSR1"));
  }
  if (dropout_began_ && last_scan_) {
    const int64_t ms = Milliseconds(now - *last_scan_);
    Decide(ms <= options_.stop_within_ms + options_.scan_timeout_ms,
           absl::StrCat("scan dropout: zero cmd_vel ", ms, " ms after the last scan"));
  }
}

Goal PeerChecks::FirstGoal() {
  std::lock_guard<std::mutex> lock(mutex_);
  sent_ = 0;
  return goals_.front();
}

std::optional<Goal> PeerChecks::OnGoalReached(double x, double y, bool ours) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!ours) {
    Print(absl::StrCat("ignored goal_reached (", x, ", ", y, "): not a goal this peer sent"));
    return std::nullopt;
  }
  if (sent_ < 0) {
    Fail(absl::StrCat("goal_reached (", x, ", ", y, ") before any goal was sent"));
    return std::nullopt;
  }
  const Goal& g = goals_[static_cast<size_t>(sent_)];
  if (!(std::abs(x - g.x) <= kSameGoal && std::abs(y - g.y) <= kSameGoal)) {
    Fail(absl::StrCat("goal_reached (", x, ", ", y, ") is not the goal last sent (", g.x, ", ", g.y,
                      ")"));
    return std::nullopt;
  }
  if (reached_ == sent_) return std::nullopt;  // the same report again: counted once
  reached_ = sent_;
  Print(absl::StrCat("goal_reached ", x, " ", y));
  if (static_cast<size_t>(sent_ + 1) >= goals_.size()) return std::nullopt;
  ++sent_;
  return goals_[static_cast<size_t>(sent_)];
}

void PeerChecks::OnStopSignal(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stop_signal_) return;
  stop_signal_ = now;
  // A stop is only measured from a robot that was driving: else the zero proves nothing.
  if (last_command_zero_) Fail("SIGUSR1 came while the bridge was not driving (a zero cmd_vel)");
  Print("stop: SIGUSR1, waiting for a zero cmd_vel");
}

bool PeerChecks::ShouldPublishScan(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (dropout_began_) return false;
  if (options_.drop_scans_after_s >= 0.0 && first_command_ &&
      now - *first_command_ >= std::chrono::duration<double>(options_.drop_scans_after_s)) {
    dropout_began_ = now;
    Print(absl::StrCat("scan dropout: no scans from ", options_.drop_scans_after_s,
                       " s after the first cmd_vel (odometry goes on)"));
    return false;
  }
  last_scan_ = now;
  return true;
}

bool PeerChecks::KeepGoing(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!timed_result_ && stop_signal_ && now - *stop_signal_ > kGiveUp) {
    Decide(false, "stop: no zero cmd_vel within 5 s of SIGUSR1");
  }
  if (!timed_result_ && dropout_began_ && last_scan_ && now - *last_scan_ > kGiveUp) {
    Decide(false, "scan dropout: no zero cmd_vel within 5 s of the last scan");
  }
  return !timed_result_;
}

void PeerChecks::Finish(bool stopped) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (timed_result_ || stopped) return;
  if (options_.measure_stop) {
    Decide(false, stop_signal_ ? "stop: the run ended before a zero cmd_vel after SIGUSR1"
                               : "stop: the run ended before SIGUSR1 came");
  } else if (options_.drop_scans_after_s >= 0.0) {
    Decide(false, dropout_began_ ? "scan dropout: the run ended before a zero cmd_vel"
                                 : "scan dropout: the run ended before the scans stopped");
  }
}

std::optional<int> PeerChecks::timed_result() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timed_result_;
}

int PeerChecks::check_failures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return check_failures_;
}

std::string PeerChecks::Summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return absl::StrCat(commands_, " cmd_vel (", zero_commands_, " zero), ", reached_ + 1,
                      " goals reached, ", check_failures_, " check failures");
}

}  // namespace mirage::robot_bridge::ros2_peer
