#ifndef MIRAGE_CORE_REMOTE_COMMAND_SCHEDULE_H_
#define MIRAGE_CORE_REMOTE_COMMAND_SCHEDULE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/remote/timed_command.h"
#include "core/robot/unicycle.h"

namespace mirage::remote {

// The robot's side of a command horizon: what it will play, when. Each accepted answer is a
// horizon - commands of one period each, the first applying at 'apply_at' - that replaces the
// schedule from 'apply_at' on; before that the robot goes on with what it had. Times are the
// robot's own clock, seconds.
//
// Answers are numbered by their requests. An answer to an older request than one already
// accepted never replaces it (a reordered answer cannot move the robot back in time), and an
// answer whose horizon has already ended is dropped. Past the end of the last horizon there is
// no command: the robot stops.
class CommandSchedule {
 public:
  // False (and nothing changes) when 'request' is not newer than the newest accepted one, when
  // the horizon is empty or its period not positive, or when it ends at or before 'now'.
  // 'states': the planner state after each step (as many as the steps), or none.
  bool Accept(uint64_t request, double apply_at, double period_s,
              const std::vector<robot::Twist>& horizon, double now,
              std::vector<std::string> states = {});

  // The command to play at time 't': the step of the horizon that covers 't' (so a late answer
  // plays the step that fits its age); nullopt before the first horizon and after the last.
  std::optional<robot::Twist> CommandAt(double t) const;

  // The planner state once the step playing at 't' is done (what the planner would hold had it
  // planned every period itself); nullopt when no step covers 't' or its horizon came without
  // states.
  std::optional<std::string> StateAfter(double t) const;

  // What the robot will carry out from 'from' to 'to' by this schedule, as the commands of a
  // Lookahead (a gap without a horizon is a zero command: the robot stops there).
  std::vector<TimedCommand> Between(double from, double to) const;

  // When the last horizon ends (-inf when there is none): the robot stops then.
  double EndsAt() const;
  // The newest accepted request (0 before any).
  uint64_t newest_request() const { return newest_request_; }
  // Forgets every horizon (the robot stopped, a new goal). Request numbers stay: an answer to
  // a request sent before still counts as old.
  void Clear();
  // Drops the horizons that ended at or before 't' (memory stays bounded).
  void Forget(double t);

 private:
  struct Segment {
    double start = 0.0;  // the first step applies here
    double period = 0.0;
    std::vector<robot::Twist> steps;
    std::vector<std::string> states;  // after each step, or empty
    double End() const { return start + period * static_cast<double>(steps.size()); }
  };
  // The segment playing at 't' and its step, or nullptr.
  const Segment* At(double t, size_t* step) const;

  std::vector<Segment> segments_;  // by start; each ends where the next starts (or its own end)
  uint64_t newest_request_ = 0;
};

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_COMMAND_SCHEDULE_H_
