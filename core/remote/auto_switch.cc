#include "core/remote/auto_switch.h"

namespace mirage::remote {

void AutoSwitch::OnAnswer(double rtt_s) {
  rtt_.Add(rtt_s);
  misses_ = rtt_s > deadline_s_ ? misses_ + 1 : 0;
  Decide();
}

void AutoSwitch::OnMiss(double at_least_s) {
  if (at_least_s > 0.0) rtt_.Add(at_least_s);
  ++misses_;
  Decide();
}

void AutoSwitch::Decide() {
  switched_ = switched_ || misses_ >= kMaxMisses ||
              (rtt_.samples() >= kMinAnswers && rtt_.Expected() > deadline_s_);
}

}  // namespace mirage::remote
