#ifndef MIRAGE_CORE_REMOTE_HORIZON_CLIENT_H_
#define MIRAGE_CORE_REMOTE_HORIZON_CLIENT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/planning/planner.h"
#include "core/planning/safety_check.h"
#include "core/remote/command_schedule.h"
#include "core/remote/onboard_check.h"
#include "core/remote/plan_ahead.h"
#include "core/remote/rtt_estimator.h"

namespace mirage::remote {

struct HorizonClientConfig {
  double period_s = 0.05;       // the robot's control period: commands change once per period
  int horizon_steps = 10;       // commands asked of each answer (0.5 s at 20 Hz)
  int max_in_flight = 4;        // requests outstanding at once
  double initial_rtt_s = 0.1;   // the round-trip estimate before the first answer
  double rtt_deviations = 2.0;  // planned round trip: mean + this many mean deviations
  planning::SafetyConfig check = OnboardCheckConfig();  // the robot's check (always on)
  robot::Limits limits;  // the robot's (a Jackal's): how the check expects it to move and brake
  // InvalidArgument naming the field unless the period and horizon are within PlanAhead's
  // bounds, max_in_flight is 1 to 64, the round-trip settings are finite and >= 0 (initial at
  // most 10 s) and the check is valid.
  absl::Status Validate() const;
};

// A request the client sent and waits for.
struct PendingRequest {
  uint64_t id = 0;
  double sent_at = 0.0;
  double apply_at = 0.0;  // when its first command is planned to apply
  Lookahead lookahead;    // what to send: the commands in flight until apply_at, the horizon
  std::string state;      // the planner state to send (the newest accepted answer's)
};

// This cycle's command and where it came from.
struct Play {
  robot::Twist cmd;
  bool from_horizon = false;  // false: no horizon covers now (none yet, or it ran out): zero
  Checked checked;            // the onboard check's verdict (kPassed when nothing to check)
};

// The robot's side of planning across a slow link (docs/remote_planning.md), transport-free so
// the bridge (real time, gRPC) and the evaluation (simulation time, a LinkModel) share it.
// Every period the robot plays the step of the newest horizon that covers now, checked against
// its newest scan; requests go out pipelined (up to max_in_flight), each saying what the robot
// will do until the moment its answer is planned to apply - now plus the expected round trip,
// rounded up to a period boundary, since commands change once per period. Not thread-safe.
class HorizonClient {
 public:
  // 'config' must be valid.
  explicit HorizonClient(const HorizonClientConfig& config);

  // The command for the period starting at 'now', checked against 'scan' (valid, the newest)
  // for the robot moving at 'measured' (CheckCommand: follow it a period, then brake).
  // Remembered as the first command of the next request.
  Play PlayAt(double now, const planning::Scan& scan, const robot::Twist& measured,
              double scan_age_s = 0.0);
  // Whether a request may go at 'now': fewer than max_in_flight outstanding, after abandoning
  // those whose horizon would already have ended (their answers would be dropped).
  bool CanSend(double now);
  // The next request, sent at 'now' (after PlayAt for this period) with a scan taken
  // 'scan_age_s' before now; it counts as in flight.
  PendingRequest Send(double now, double scan_age_s = 0.0);
  // The answer to request 'id' arrived at 'now'. False when it is dropped: unknown (abandoned,
  // or sent before a Reset) id, a horizon that is not the steps asked for or not finite
  // (malformed(): a server to distrust), older than an accepted answer, or its horizon is over.
  // Its round trip is measured either way; an abandoned request counts as its age then.
  // 'state' is the planner state after the first step; 'step_states' (one per step, or none
  // from a server that sends only the first) after each, so that a request sends the state of
  // the step played just before its answer applies - the planner's state machine (recovery's
  // phases) then advances one step per period however many requests are in flight, rather
  // than one per round trip.
  bool OnAnswer(uint64_t id, double now, const std::vector<robot::Twist>& horizon,
                const std::string& state, std::vector<std::string> step_states = {});
  // Request 'id' failed (an error, a deadline): its slot is free.
  void OnFailure(uint64_t id);
  // Forgets the horizons, the planner state and the requests in flight (a new goal, a safety
  // stop): their answers, planned for before, are dropped as unknown.
  void Reset();
  // The round trip of the newest answer that arrived (0 before any), seconds.
  double last_rtt_s() const { return last_rtt_s_; }
  // Answers dropped as malformed (wrong step count, non-finite commands).
  int64_t malformed() const { return malformed_; }

  const RttEstimator& rtt() const { return rtt_; }
  int in_flight() const { return static_cast<int>(pending_.size()); }
  const CommandSchedule& schedule() const { return schedule_; }
  const HorizonClientConfig& config() const { return config_; }

 private:
  double HorizonS() const { return config_.period_s * config_.horizon_steps; }
  static bool WellFormed(const std::vector<robot::Twist>& horizon, int steps);

  HorizonClientConfig config_;
  CommandSchedule schedule_;
  RttEstimator rtt_;
  std::vector<PendingRequest> pending_;  // oldest first
  uint64_t next_id_ = 1;
  std::string state_;
  double played_at_ = -1.0;  // the period the last PlayAt was for
  robot::Twist played_;
  robot::Twist previous_;  // what was played the period before
  double last_rtt_s_ = 0.0;
  int64_t malformed_ = 0;
};

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_HORIZON_CLIENT_H_
