#include "core/remote/horizon_client.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"

namespace mirage::remote {

absl::Status HorizonClientConfig::Validate() const {
  Lookahead bounds;
  bounds.steps = horizon_steps;
  bounds.period_s = period_s;
  if (absl::Status st = ValidateLookahead(bounds); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("HorizonClientConfig: ", st.message()));
  }
  if (max_in_flight < 1 || max_in_flight > 64) {
    return absl::InvalidArgumentError("HorizonClientConfig.max_in_flight must be in [1, 64]");
  }
  if (!(initial_rtt_s >= 0.0 && initial_rtt_s <= 10.0) ||
      !(rtt_deviations >= 0.0 && std::isfinite(rtt_deviations))) {
    return absl::InvalidArgumentError(
        "HorizonClientConfig: initial_rtt_s must be in [0, 10] and rtt_deviations finite, >= 0");
  }
  if (absl::Status st = limits.Validate(); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("HorizonClientConfig.limits: ", st.message()));
  }
  if (absl::Status st = check.Validate(); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("HorizonClientConfig.check: ", st.message()));
  }
  return absl::OkStatus();
}

HorizonClient::HorizonClient(const HorizonClientConfig& config)
    : config_(config), rtt_(config.initial_rtt_s, config.rtt_deviations) {}

Play HorizonClient::PlayAt(double now, const planning::Scan& scan, const robot::Twist& measured,
                           double scan_age_s) {
  Play play;
  schedule_.Forget(now);
  if (std::optional<robot::Twist> cmd = schedule_.CommandAt(now)) {
    play.from_horizon = true;
    play.checked = CheckCommand(
        config_.check, scan, Motion{measured, config_.limits, config_.period_s, scan_age_s}, *cmd);
    play.cmd = play.checked.cmd;
  }
  if (played_at_ != now) previous_ = played_;
  played_at_ = now;
  played_ = play.cmd;
  return play;
}

bool HorizonClient::CanSend(double now) {
  const double horizon = HorizonS();
  // An abandoned request still says something of the round trip: it is at least its age. So a
  // link that slowed past the horizon raises the estimate instead of freezing it.
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const PendingRequest& p) {
                                  if (p.apply_at + horizon > now) return false;
                                  rtt_.Add(now - p.sent_at);
                                  return true;
                                }),
                 pending_.end());
  return static_cast<int>(pending_.size()) < config_.max_in_flight;
}

PendingRequest HorizonClient::Send(double now, double scan_age_s) {
  const double period = config_.period_s;
  const double age = std::clamp(scan_age_s, 0.0, 0.5 * kMaxInFlightS);
  // The whole of the in-flight time (the scan's age included) stays within what a Lookahead
  // may carry, in whole periods.
  const double max_periods = std::max(1.0, std::floor((kMaxInFlightS - age) / period + 1e-9));
  const double periods = std::clamp(std::ceil(rtt_.Expected() / period - 1e-9), 1.0, max_periods);
  const double ahead = periods * period;
  PendingRequest r;
  r.id = next_id_++;
  r.sent_at = now;
  r.apply_at = now + ahead;
  r.lookahead.steps = config_.horizon_steps;
  r.lookahead.period_s = period;
  // From the scan: what the robot did since it (the previous period's command), this period's
  // command as played, then what the schedule will play until apply_at. Past kMaxInFlight
  // entries the rest is folded into the last one (its time kept, its command the last's).
  if (age > 0.0) r.lookahead.in_flight.push_back({played_at_ == now ? previous_ : played_, age});
  const robot::Twist first = played_at_ == now ? played_ : robot::Twist{};
  r.lookahead.in_flight.push_back({first, period});
  for (const TimedCommand& c : schedule_.Between(now + period, r.apply_at)) {
    if (r.lookahead.in_flight.size() >= static_cast<size_t>(kMaxInFlight)) {
      r.lookahead.in_flight.back().duration_s += c.duration_s;
    } else {
      r.lookahead.in_flight.push_back(c);
    }
  }
  // The state once the step before apply_at is played; the newest answer's when the schedule
  // does not say (none yet, a gap, a server without step states).
  r.state = schedule_.StateAfter(r.apply_at - period).value_or(state_);
  pending_.push_back(r);
  return r;
}

bool HorizonClient::OnAnswer(uint64_t id, double now, const std::vector<robot::Twist>& horizon,
                             const std::string& state, std::vector<std::string> step_states) {
  auto it = std::find_if(pending_.begin(), pending_.end(),
                         [id](const PendingRequest& p) { return p.id == id; });
  if (it == pending_.end()) return false;
  const PendingRequest request = *it;
  pending_.erase(it);
  last_rtt_s_ = now - request.sent_at;
  rtt_.Add(last_rtt_s_);
  if (!WellFormed(horizon, request.lookahead.steps)) {
    ++malformed_;
    return false;
  }
  if (!step_states.empty() && step_states.size() != horizon.size()) {
    ++malformed_;
    return false;
  }
  if (!schedule_.Accept(id, request.apply_at, config_.period_s, horizon, now,
                        std::move(step_states))) {
    return false;
  }
  state_ = state;
  return true;
}

bool HorizonClient::WellFormed(const std::vector<robot::Twist>& horizon, int steps) {
  if (static_cast<int>(horizon.size()) != steps) return false;
  for (const robot::Twist& t : horizon) {
    if (!std::isfinite(t.v) || !std::isfinite(t.w)) return false;
  }
  return true;
}

void HorizonClient::OnFailure(uint64_t id) {
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [id](const PendingRequest& p) { return p.id == id; }),
                 pending_.end());
}

void HorizonClient::Reset() {
  schedule_.Clear();
  state_.clear();
  pending_.clear();  // their answers were planned for before: unknown ids from now on
}

}  // namespace mirage::remote
