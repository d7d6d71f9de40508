#include "proto/convert/lookahead.h"

#include <algorithm>

namespace mirage::proto_convert {
namespace {
constexpr double kDefaultHorizonPeriodS = 0.05;
}  // namespace

remote::Lookahead ToLookahead(const v1::Lookahead& proto) {
  remote::Lookahead out;
  out.in_flight.reserve(static_cast<size_t>(proto.in_flight_size()));
  for (const v1::TimedCommand& c : proto.in_flight()) {
    out.in_flight.push_back({{c.cmd().v(), c.cmd().w()}, c.duration_s()});
  }
  // uint32 on the wire: anything past the int range is as invalid as 21, so cap it there.
  out.steps = proto.horizon_steps() == 0
                  ? 1
                  : static_cast<int>(std::min<uint32_t>(proto.horizon_steps(), 1u << 30));
  out.period_s =
      proto.horizon_period_s() == 0.0 ? kDefaultHorizonPeriodS : proto.horizon_period_s();
  return out;
}

void ToLookaheadProto(const remote::Lookahead& lookahead, v1::Lookahead* proto) {
  proto->clear_in_flight();
  for (const remote::TimedCommand& c : lookahead.in_flight) {
    v1::TimedCommand* t = proto->add_in_flight();
    t->mutable_cmd()->set_v(c.cmd.v);
    t->mutable_cmd()->set_w(c.cmd.w);
    t->set_duration_s(c.duration_s);
  }
  proto->set_horizon_steps(static_cast<uint32_t>(std::max(0, lookahead.steps)));
  proto->set_horizon_period_s(lookahead.period_s);
}

void ToHorizon(const remote::PlanAheadOutput& out, v1::PlanResponse* response) {
  response->clear_horizon();
  for (const robot::Twist& t : out.horizon) {
    v1::Twist2D* h = response->add_horizon();
    h->set_v(t.v);
    h->set_w(t.w);
  }
  response->clear_horizon_states();
  for (const std::string& s : out.states) response->add_horizon_states(s);
  v1::Pose2D* p = response->mutable_predicted_pose();
  p->set_x(out.predicted.pose.x);
  p->set_y(out.predicted.pose.y);
  p->set_yaw(out.predicted.pose.yaw);
}

std::vector<robot::Twist> FromHorizon(const v1::PlanResponse& response) {
  std::vector<robot::Twist> out;
  if (response.horizon_size() == 0) {
    out.push_back({response.cmd().v(), response.cmd().w()});
    return out;
  }
  out.reserve(static_cast<size_t>(response.horizon_size()));
  for (const v1::Twist2D& t : response.horizon()) out.push_back({t.v(), t.w()});
  return out;
}

std::vector<std::string> FromHorizonStates(const v1::PlanResponse& response) {
  return {response.horizon_states().begin(), response.horizon_states().end()};
}

}  // namespace mirage::proto_convert
