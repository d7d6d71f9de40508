// Fuzzes what a Plan or PlanStream call does with its bytes: parse a mirage.v1.PlanRequest,
// convert and validate it (proto_convert::ToPlanInput), and plan with a shipped planner (the
// one the request names, else one picked from the policy name, so that every planner is
// reached). Properties:
//  - every refusal is INVALID_ARGUMENT (the code the server maps to the client's fault);
//  - a command comes only from valid input: no NaN or negative range, finite goal, velocity,
//    max_speed, path and sensor pose (checked on the raw message, independently of the code
//    under test);
//  - a command is finite and within the robot's velocity bounds;
//  - the planner state it returns is accepted back (the next cycle of a stream).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_models.h"
#include "mirage/v1/planner_service.pb.h"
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

// What a valid request must satisfy, read from the message itself.
bool ValuesValid(const v1::PlanRequest& r) {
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
  if (!(std::abs(r.velocity().v()) <= mirage::planning::kMaxMeasuredSpeed &&
        std::abs(r.velocity().w()) <= mirage::planning::kMaxMeasuredSpeed)) {
    return false;
  }
  if (!std::isfinite(r.max_speed()) || r.max_speed() < 0.0) return false;
  for (const v1::Point2D& p : r.global_path().points()) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
  }
  return true;
}

void CheckCommand(const mirage::planning::PlanOutput& out, const std::string& planner) {
  FUZZ_CHECK(std::isfinite(out.cmd.v) && std::isfinite(out.cmd.w), "%s: command (%g, %g)",
             planner.c_str(), out.cmd.v, out.cmd.w);
  // The Jackal's bounds (robot::Limits): v in [-0.5, 2], |w| <= 3.14, with rounding slack.
  FUZZ_CHECK(out.cmd.v >= -0.5 - 1e-6 && out.cmd.v <= 2.0 + 1e-6 && std::abs(out.cmd.w) <= 3.15,
             "%s: command (%g, %g) outside the robot's bounds", planner.c_str(), out.cmd.v,
             out.cmd.w);
}

// The cost property (issue 14): every request is planned within a bound of compute time
// whatever its values - its work is bounded by its sizes (at most 100000 beams and 10000 path
// points). 50 ms in an optimised build (the slowest shipped policy on the largest request
// takes about 12 ms); sanitized builds run about 3x slower, 500 ms leaves room for a busy CI.
// Memory is bounded by libFuzzer's -rss_limit_mb in fuzz/run_fuzzers.sh.
void CheckCost(std::chrono::steady_clock::time_point start, const std::string& planner,
               const char* what) {
  constexpr double kMaxMs = mirage::testing::kSanitized ? 500.0 : 50.0;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  FUZZ_CHECK(ms <= kMaxMs, "%s: the %s took %.1f ms, over the %.0f ms bound", planner.c_str(), what,
             ms, kMaxMs);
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
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<mirage::planning::PlanOutput> out = planner->Plan(*input);
  CheckCost(start, name, "first cycle");
  FUZZ_LOG("%s: %s", name.c_str(),
           out.ok() ? absl::StrCat("cmd ", out->cmd.v, " ", out->cmd.w).c_str()
                    : out.status().ToString().c_str());
  if (!out.ok()) {
    // INTERNAL: the network's output was not finite for this (valid) input; refused, not sent.
    FUZZ_CHECK(out.status().code() == absl::StatusCode::kInvalidArgument ||
                   out.status().code() == absl::StatusCode::kInternal,
               "%s: %s", name.c_str(), out.status().ToString().c_str());
    return 0;
  }
  FUZZ_CHECK(ValuesValid(request), "%s answered a request with invalid values", name.c_str());
  CheckCommand(*out, name);

  input->state = out->state;  // the next cycle of the same session
  const auto next_start = std::chrono::steady_clock::now();
  absl::StatusOr<mirage::planning::PlanOutput> next = planner->Plan(*input);
  CheckCost(next_start, name, "second cycle");
  FUZZ_CHECK(next.ok(), "%s refused its own state: %s", name.c_str(),
             next.status().ToString().c_str());
  CheckCommand(*next, name);
  return 0;
}
