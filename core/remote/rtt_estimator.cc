#include "core/remote/rtt_estimator.h"

#include <cmath>

namespace mirage::remote {
namespace {
constexpr double kAlpha = 1.0 / 8.0;  // RFC 6298's gains
constexpr double kBeta = 1.0 / 4.0;
}  // namespace

RttEstimator::RttEstimator(double initial_s, double deviations)
    : srtt_(initial_s), rttvar_(0.0), deviations_(deviations) {}

void RttEstimator::Add(double rtt_s) {
  if (!(rtt_s >= 0.0) || !std::isfinite(rtt_s)) return;
  if (samples_ == 0) {
    srtt_ = rtt_s;
    rttvar_ = 0.5 * rtt_s;
  } else {
    rttvar_ = (1.0 - kBeta) * rttvar_ + kBeta * std::abs(srtt_ - rtt_s);
    srtt_ = (1.0 - kAlpha) * srtt_ + kAlpha * rtt_s;
  }
  if (samples_ < 1000000) ++samples_;
}

double RttEstimator::Expected() const { return srtt_ + deviations_ * rttvar_; }

}  // namespace mirage::remote
