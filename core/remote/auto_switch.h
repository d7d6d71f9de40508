#ifndef MIRAGE_CORE_REMOTE_AUTO_SWITCH_H_
#define MIRAGE_CORE_REMOTE_AUTO_SWITCH_H_

#include "core/remote/rtt_estimator.h"

namespace mirage::remote {

// The "auto" link mode's rule, shared by the bridge and the evaluation: the old (sync) link
// while its round trip fits the deadline; the new (predictive) one, for good, once the round
// trip (mean + 2 deviations, over at least kMinAnswers answers) outgrows the deadline or
// kMaxMisses deadlines in a row were missed.
class AutoSwitch {
 public:
  static constexpr int kMinAnswers = 8;
  static constexpr int kMaxMisses = 3;

  explicit AutoSwitch(double deadline_s) : deadline_s_(deadline_s) {}

  // An exchange on the old link that came back after 'rtt_s' (past the deadline: a miss too).
  void OnAnswer(double rtt_s);
  // One that did not come back in time; 'at_least_s' (> 0) is a lower bound of its round trip.
  void OnMiss(double at_least_s);
  // Whether to use the new link from now on.
  bool Predictive() const { return switched_; }

 private:
  void Decide();

  double deadline_s_;
  RttEstimator rtt_;
  int misses_ = 0;
  bool switched_ = false;
};

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_AUTO_SWITCH_H_
