#ifndef MIRAGE_PROTO_CONVERT_LOOKAHEAD_H_
#define MIRAGE_PROTO_CONVERT_LOOKAHEAD_H_

#include <string>
#include <vector>

#include "core/remote/plan_ahead.h"
#include "mirage/v1/planner_service.pb.h"

namespace mirage::proto_convert {

// The core Lookahead of a request's lookahead field: every in-flight command copied, a zero
// horizon_steps as 1 and a zero horizon_period_s as 0.05 s (the proto's documented defaults).
// Values are checked by remote::ValidateLookahead, which PlanAhead runs.
remote::Lookahead ToLookahead(const v1::Lookahead& proto);
// The inverse, for robots building requests.
void ToLookaheadProto(const remote::Lookahead& lookahead, v1::Lookahead* proto);

// The horizon, its states and the predicted pose of a PlanAhead answer into 'response' (the
// rest of it is ToPlanResponse's, from 'out.first').
void ToHorizon(const remote::PlanAheadOutput& out, v1::PlanResponse* response);
// A response's horizon; its 'cmd' alone when it has none.
std::vector<robot::Twist> FromHorizon(const v1::PlanResponse& response);
// A response's planner state after each horizon step (none from a server that sends only the
// first: PlanResponse.planner_state).
std::vector<std::string> FromHorizonStates(const v1::PlanResponse& response);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_LOOKAHEAD_H_
