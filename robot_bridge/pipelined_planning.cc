#include "robot_bridge/pipelined_planning.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "proto/convert/lookahead.h"

namespace mirage::robot_bridge {

PipelinedPlanning::PipelinedPlanning(const remote::HorizonClientConfig& config, RequestPool* pool)
    : client_(config), pool_(pool) {}

PipelinedCycle PipelinedPlanning::Cycle(double raw_t, const planning::Scan& scan, double scan_age_s,
                                        const robot::Twist& measured, v1::PlanRequest* request) {
  if (!started_) {
    origin_ = raw_t;
    started_ = true;
  }
  const double period = client_.config().period_s;
  // A clock that is a sum of steps (a simulator's) is on the grid to rounding: kept as it is.
  const double grid = origin_ + std::round((raw_t - origin_) / period) * period;
  const double t = std::abs(raw_t - grid) < 1e-6 ? raw_t : grid;
  const double age = std::max(0.0, scan_age_s + (raw_t - t));
  PipelinedCycle out;
  Collect(t, &out);
  const remote::Play play = client_.PlayAt(t, scan, measured, age);
  out.has_command = play.from_horizon;
  out.cmd = play.cmd;
  out.verdict = play.checked.verdict;
  out.mode = mode_;
  out.server = server_;
  if (!play.from_horizon) {
    out.reason =
        client_.schedule().newest_request() == 0 ? "no horizon yet" : "the horizon ran out";
    if (!last_error_.empty()) absl::StrAppend(&out.reason, " (", last_error_, ")");
  }
  if (client_.CanSend(t)) Send(t, age, request);
  return out;
}

void PipelinedPlanning::Collect(double t, PipelinedCycle* out) {
  for (RequestPool::Answer& c : pool_->Poll(t)) {
    if (!c.response.ok()) {
      ++out->errors;
      client_.OnFailure(c.id);
      last_error_ = absl::StrCat("server: ", absl::StatusCodeToString(c.response.status().code()),
                                 ": ", c.response.status().message());
      continue;
    }
    ++out->answers;
    const v1::PlanResponse& r = *c.response;
    if (!r.has_predicted_pose()) {  // a server that ignored the lookahead: planned for the scan
      ++out->errors;
      client_.OnFailure(c.id);
      last_error_ = "the server answered without a horizon (does it plan ahead?)";
      continue;
    }
    const int64_t malformed = client_.malformed();
    if (client_.OnAnswer(c.id, c.arrived_at, proto_convert::FromHorizon(r), r.planner_state(),
                         proto_convert::FromHorizonStates(r))) {
      mode_ = r.mode();
      server_ = c.server;
      last_error_.clear();
    } else if (client_.malformed() > malformed) {
      ++out->errors;
      last_error_ =
          "a malformed horizon (not the steps asked for, not finite, or its states not one a "
          "step): dropped";
    }
    out->rtt_ms = 1e3 * client_.last_rtt_s();
  }
}

void PipelinedPlanning::Send(double t, double scan_age_s, v1::PlanRequest* request) {
  const remote::PendingRequest pending = client_.Send(t, scan_age_s);
  proto_convert::ToLookaheadProto(pending.lookahead, request->mutable_lookahead());
  request->set_planner_state(pending.state);
  // Useless once its horizon would have ended; the server drops it past that.
  const double life_s =
      pending.apply_at - t + client_.config().period_s * client_.config().horizon_steps;
  if (!pool_->Submit(pending.id, *request, t, life_s)) client_.OnFailure(pending.id);
}

void PipelinedPlanning::Reset() {
  client_.Reset();
  mode_ = v1::MODE_UNSPECIFIED;
  last_error_.clear();
}

}  // namespace mirage::robot_bridge
