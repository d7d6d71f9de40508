#ifndef MIRAGE_CORE_REMOTE_TIMED_COMMAND_H_
#define MIRAGE_CORE_REMOTE_TIMED_COMMAND_H_

#include <vector>

#include "core/robot/unicycle.h"

namespace mirage::remote {

// A velocity command the robot carries out for 'duration_s' seconds.
struct TimedCommand {
  robot::Twist cmd;
  double duration_s = 0.0;
};

// The total duration of 'commands', seconds.
inline double TotalDuration(const std::vector<TimedCommand>& commands) {
  double total = 0.0;
  for (const TimedCommand& c : commands) total += c.duration_s;
  return total;
}

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_TIMED_COMMAND_H_
