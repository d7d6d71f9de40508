// Fuzzes what a Plan or PlanStream call does with its bytes: parse a mirage.v1.PlanRequest,
// convert and validate it (proto_convert::ToPlanInput), and plan with a shipped planner (the
// one the request names, else one picked from the policy name, so that every planner is
// reached) as the server does: with a lookahead, its whole horizon (remote::PlanAhead). One
// input in four without a lookahead (picked by its bytes, so a finding reproduces) is given
// the largest one a request may carry, so that the horizon's cost is tried on every seed's
// sizes (the seeds, from a bridge's drive, carry none). Properties:
//  - every refusal is INVALID_ARGUMENT (the code the server maps to the client's fault);
//  - a command comes only from valid input: no NaN or negative range, finite goal, velocity,
//    max_speed, path, sensor pose and lookahead (checked on the raw message, independently of
//    the code under test);
//  - every command (each of a horizon's) is finite and within the robot's velocity bounds;
//  - the planner state it returns is accepted back (the next cycle of a stream);
//  - each cycle, a horizon's included, is planned within the cost bound (CheckCost).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/remote/plan_ahead.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_models.h"
#include "mirage/v1/planner_service.pb.h"
#include "proto/convert/lookahead.h"
#include "proto/convert/plan_request.h"
#include "server/policy_registry.h"
#include "tests/support/sanitizers.h"

namespace {

using mirage::planning::Planner;
namespace v1 = mirage::v1;

std::shared_ptr<const mirage::server::PolicyRegistry> registry;
std::vector<const Planner*> planners;

bool Finite(const v1::Pose2D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.yaw());
}

bool WithinSpeed(double v, double w) {
  return std::abs(v) <= mirage::planning::kMaxMeasuredSpeed &&
         std::abs(w) <= mirage::planning::kMaxMeasuredSpeed;  // false for NaN
}

// The lookahead bounds of docs/service.md, read from the message itself.
bool LookaheadValid(const v1::Lookahead& l) {
  if (l.in_flight_size() > 64) return false;
  double total = 0.0;
  for (const v1::TimedCommand& c : l.in_flight()) {
    if (!WithinSpeed(c.cmd().v(), c.cmd().w())) return false;
    if (!(c.duration_s() >= 0.0 && c.duration_s() <= 2.0)) return false;
    total += c.duration_s();
  }
  if (total > 2.0 + 1e-9 || l.horizon_steps() > 20) return false;
  return l.horizon_period_s() == 0.0 ||
         (l.horizon_period_s() >= 0.01 && l.horizon_period_s() <= 1.0);
}

// What a valid request must satisfy, read from the message itself.
bool ValuesValid(const v1::PlanRequest& r) {
  if (r.has_lookahead() && !LookaheadValid(r.lookahead())) return false;
  for (float range : r.scan().ranges()) {
    if (std::isnan(range) || range < 0.0f) return false;
  }
  if (r.scan().has_sensor_pose() && !Finite(r.scan().sensor_pose())) return false;
  const v1::Goal& g = r.goal();
  if (g.has_robot_frame() &&
      !(std::isfinite(g.robot_frame().x()) && std::isfinite(g.robot_frame().y()))) {
    return false;
  }
  if (g.has_odom_frame() &&
      !(Finite(g.odom_frame().robot_pose()) && std::isfinite(g.odom_frame().goal().x()) &&
        std::isfinite(g.odom_frame().goal().y()))) {
    return false;
  }
  if (!WithinSpeed(r.velocity().v(), r.velocity().w())) return false;
  if (!std::isfinite(r.max_speed()) || r.max_speed() < 0.0) return false;
  for (const v1::Point2D& p : r.global_path().points()) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
  }
  return true;
}

void CheckCommand(const mirage::robot::Twist& cmd, const std::string& planner) {
  FUZZ_CHECK(std::isfinite(cmd.v) && std::isfinite(cmd.w), "%s: command (%g, %g)", planner.c_str(),
             cmd.v, cmd.w);
  // The Jackal's bounds (robot::Limits): v in [-0.5, 2], |w| <= 3.14, with rounding slack.
  FUZZ_CHECK(cmd.v >= -0.5 - 1e-6 && cmd.v <= 2.0 + 1e-6 && std::abs(cmd.w) <= 3.15,
             "%s: command (%g, %g) outside the robot's bounds", planner.c_str(), cmd.v, cmd.w);
}

// The cost property (issue 14): every request is planned within a bound of compute time
// whatever its values - its work is bounded by its sizes (at most 100000 beams and 10000 path
// points; a horizon of at most 20 steps, each on at most 4096 beams and 1000 path points).
// 50 ms in an optimised build (the slowest shipped policy on the largest request takes about
// 12 ms, on the largest lookahead about 22 ms: far_goal_test); sanitized builds run about 3x
// slower, 500 ms leaves room for a busy CI. Memory is bounded by libFuzzer's -rss_limit_mb in
// fuzz/run_fuzzers.sh.
void CheckCost(std::chrono::steady_clock::time_point start, const std::string& planner,
               const char* what) {
  constexpr double kMaxMs = mirage::testing::kSanitized ? 500.0 : 50.0;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  FUZZ_CHECK(ms <= kMaxMs, "%s: the %s took %.1f ms, over the %.0f ms bound", planner.c_str(), what,
             ms, kMaxMs);
}

// For one input in four without a lookahead: the largest a request may carry (64 commands of
// the measured velocity in flight over 2 s, 20 horizon steps).
void MaybeAddLookahead(const uint8_t* data, size_t size, v1::PlanRequest* request) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (request->has_lookahead() || std::hash<std::string_view>{}(bytes) % 4 != 0) return;
  mirage::remote::Lookahead ahead;
  const mirage::robot::Twist velocity{request->velocity().v(), request->velocity().w()};
  ahead.in_flight.assign(mirage::remote::kMaxInFlight,
                         mirage::remote::TimedCommand{velocity, mirage::remote::kMaxInFlightS /
                                                                    mirage::remote::kMaxInFlight});
  ahead.steps = mirage::remote::kMaxHorizonSteps;
  ahead.period_s = 0.05;
  mirage::proto_convert::ToLookaheadProto(ahead, request->mutable_lookahead());
}

// One cycle as the server plans it: with a lookahead the whole horizon ('horizon' gets its
// commands), else one plan; its cost is checked.
absl::StatusOr<mirage::planning::PlanOutput> Cycle(const Planner& planner,
                                                   const mirage::planning::PlanInput& input,
                                                   const v1::PlanRequest& request, const char* what,
                                                   std::vector<mirage::robot::Twist>* horizon) {
  const auto start = std::chrono::steady_clock::now();
  horizon->clear();
  absl::StatusOr<mirage::planning::PlanOutput> out;
  if (request.has_lookahead()) {
    absl::StatusOr<mirage::remote::PlanAheadOutput> ahead = mirage::remote::PlanAhead(
        planner, input, mirage::proto_convert::ToLookahead(request.lookahead()));
    if (ahead.ok()) {
      *horizon = ahead->horizon;
      out = std::move(ahead->first);
    } else {
      out = ahead.status();
    }
  } else {
    out = planner.Plan(input);
  }
  CheckCost(start, planner.info().name, what);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  auto loaded = mirage::server::PolicyRegistry::Load(mirage::fuzz::ModelsDir(),
                                                     mirage::planning::PlannerConfig{});
  FUZZ_CHECK(loaded.ok(), "loading the shipped models: %s",
             std::string(loaded.status().message()).c_str());
  registry = *std::move(loaded);
  for (const auto& [name, planner] : registry->planners()) planners.push_back(planner.get());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  v1::PlanRequest request;
  // What does not parse is refused by gRPC's deserialisation before any of our code runs.
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  MaybeAddLookahead(data, size, &request);
  const Planner* planner = registry->Find(request.policy());
  if (planner == nullptr) {
    planner = planners[std::hash<std::string>{}(request.policy()) % planners.size()];
  }
  const std::string& name = planner->info().name;

  absl::StatusOr<mirage::planning::PlanInput> input = mirage::proto_convert::ToPlanInput(request);
  if (!input.ok()) {
    FUZZ_CHECK(input.status().code() == absl::StatusCode::kInvalidArgument, "ToPlanInput: %s",
               input.status().ToString().c_str());
    return 0;
  }
  std::vector<mirage::robot::Twist> horizon;
  absl::StatusOr<mirage::planning::PlanOutput> out =
      Cycle(*planner, *input, request, "first cycle", &horizon);
  FUZZ_LOG("%s: %s, %zu horizon steps", name.c_str(),
           out.ok() ? absl::StrCat("cmd ", out->cmd.v, " ", out->cmd.w).c_str()
                    : out.status().ToString().c_str(),
           horizon.size());
  if (!out.ok()) {
    // INTERNAL: the network's output was not finite for this (valid) input; refused, not sent.
    FUZZ_CHECK(out.status().code() == absl::StatusCode::kInvalidArgument ||
                   out.status().code() == absl::StatusCode::kInternal,
               "%s: %s", name.c_str(), out.status().ToString().c_str());
    return 0;
  }
  FUZZ_CHECK(ValuesValid(request), "%s answered a request with invalid values", name.c_str());
  CheckCommand(out->cmd, name);
  for (const mirage::robot::Twist& t : horizon) CheckCommand(t, name);

  input->state = out->state;  // the next cycle of the same session
  absl::StatusOr<mirage::planning::PlanOutput> next =
      Cycle(*planner, *input, request, "second cycle", &horizon);
  FUZZ_CHECK(next.ok(), "%s refused its own state: %s", name.c_str(),
             next.status().ToString().c_str());
  CheckCommand(next->cmd, name);
  for (const mirage::robot::Twist& t : horizon) CheckCommand(t, name);
  return 0;
}
