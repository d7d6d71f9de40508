#ifndef MIRAGE_CORE_REMOTE_RTT_ESTIMATOR_H_
#define MIRAGE_CORE_REMOTE_RTT_ESTIMATOR_H_

namespace mirage::remote {

// The round trip to the planner as TCP estimates it (RFC 6298): a smoothed mean and a smoothed
// mean deviation of the measured round trips. The robot plans its requests with Expected() - the
// mean plus 'deviations' deviations, so most answers arrive before the time they were planned
// for, and a late one plays the step of its horizon that fits its age.
class RttEstimator {
 public:
  // 'initial_s': the estimate before the first measurement; 'deviations': k in mean + k * dev.
  explicit RttEstimator(double initial_s = 0.1, double deviations = 2.0);

  // One measured round trip, seconds (ignored unless finite and >= 0).
  void Add(double rtt_s);
  // Mean + deviations * deviation, seconds (the initial estimate before any measurement).
  double Expected() const;
  double smoothed() const { return srtt_; }
  double deviation() const { return rttvar_; }
  int samples() const { return samples_; }

 private:
  double srtt_;
  double rttvar_;
  double deviations_;
  int samples_ = 0;
};

}  // namespace mirage::remote

#endif  // MIRAGE_CORE_REMOTE_RTT_ESTIMATOR_H_
