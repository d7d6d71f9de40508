// `mirage plan`: one planning cycle through a server, for debugging.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/commands/run_view.h"
#include "client/commands/server_options.h"
#include "client/service/planner_client.h"
#include "core/common/atomic_file.h"
#include "core/common/json_string.h"
#include "core/geometry/lidar_spec.h"
#include "core/planning/planner.h"
#include "core/sim/barn_paths.h"
#include "proto/convert/plan_request.h"

namespace mirage::client {
namespace {

constexpr char kCommand[] = "plan";

struct PlanOptions {
  ChannelOptions server;
  std::string policy = "hlsd-1.0";
  std::string scan;  // text file of ranges
  bool open = false;
  std::string world;       // with 'trajectory': the run's BARN world
  std::string walls;       // default: beside 'world'
  std::string trajectory;  // a run's trajectory CSV from `mirage eval`
  double time = 0.0;       // s into the run
  double angle_min = geometry::LidarSpec::Ust10lx().angle_min;  // default: the UST-10LX
  double angle_increment = geometry::LidarSpec::Ust10lx().angle_increment;
  double range_min = geometry::LidarSpec::Ust10lx().range_min;
  double range_max = 30.0;
  std::vector<double> goal = {3.0, 0.0};      // x, y in the robot frame, m
  std::vector<double> velocity = {0.0, 0.0};  // v, w
  double max_speed = 0.0;
  double timeout = 5.0;
  bool json = false;
};

// Ranges from text: numbers separated by spaces, commas or newlines; "inf" is no return;
// '#' starts a comment. InvalidArgument naming the file and line for anything else.
absl::StatusOr<std::vector<float>> ParseRanges(const std::string& text, const std::string& name) {
  std::vector<float> ranges;
  int line_no = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_no;
    line = line.substr(0, line.find('#'));
    for (absl::string_view tok :
         absl::StrSplit(line, absl::ByAnyChar(" \t,\r"), absl::SkipEmpty())) {
      float v = 0.0f;
      if (tok == "inf" || tok == "+inf" || tok == "Inf") {
        v = std::numeric_limits<float>::infinity();
      } else if (!absl::SimpleAtof(tok, &v)) {
        return absl::InvalidArgumentError(
            absl::StrCat(name, ":", line_no, ": '", tok, "' is not a range"));
      }
      ranges.push_back(v);
    }
  }
  if (ranges.empty()) return absl::InvalidArgumentError(absl::StrCat(name, ": no ranges"));
  return ranges;
}

const char* ModeName(v1::Mode m) {
  switch (m) {
    case v1::MODE_FOLLOW:
      return "follow";
    case v1::MODE_TURN_IN_PLACE:
      return "turn_in_place";
    case v1::MODE_SLOW_DOWN:
      return "slow_down";
    case v1::MODE_RECOVERY:
      return "recovery";
    case v1::MODE_GOAL_REACHED:
      return "goal_reached";
    default:
      return "unspecified";
  }
}

std::string Hex(const std::string& bytes) {
  std::string out;
  for (unsigned char c : bytes) out += absl::StrFormat("%02x", c);
  return out;
}

// What the robot of the recorded run saw at --time: the scan (layout and ranges), the goal in
// its frame and its velocity, into 'in'; the run's pose printed unless --json.
absl::Status ApplyRunView(const PlanOptions& o, planning::PlanInput* in) {
  const std::string walls = o.walls.empty() ? sim::WallsBeside(o.world) : o.walls;
  absl::StatusOr<RunView> view = ViewFromRun(o.world, walls, o.trajectory, o.time);
  if (!view.ok()) return view.status();
  in->scan.layout.angle_min = view->lidar.angle_min;
  in->scan.layout.angle_increment = view->lidar.angle_increment;
  in->scan.layout.range_min = view->lidar.range_min;
  in->scan.layout.range_max = view->lidar.range_max;
  in->scan.ranges = view->ranges;
  in->goal = {view->goal_in_robot.x, view->goal_in_robot.y};
  in->velocity = {view->v, view->w};
  if (!o.json) {
    std::printf(
        "run at t = %.2f s: pose (%.3f, %.3f, %.3f), goal (%.3f, %.3f) in the robot "
        "frame, v %.3f m/s, w %.3f rad/s\n",
        view->t, view->pose.x, view->pose.y, view->pose.yaw, view->goal_in_robot.x,
        view->goal_in_robot.y, view->v, view->w);
  }
  return absl::OkStatus();
}

// The planner's input: the options' scan layout, goal and velocity with an open field's
// ranges, then the recorded run's view (--trajectory) or the ranges of the --scan file.
absl::StatusOr<planning::PlanInput> MakePlanInput(const PlanOptions& o) {
  planning::PlanInput in;
  in.scan.layout.angle_min = o.angle_min;
  in.scan.layout.angle_increment = o.angle_increment;
  in.scan.layout.range_min = o.range_min;
  in.scan.layout.range_max = o.range_max;
  in.scan.ranges.assign(geometry::LidarSpec::Ust10lx().beams,
                        std::numeric_limits<float>::infinity());
  in.goal = {o.goal[0], o.goal[1]};
  in.velocity = {o.velocity[0], o.velocity[1]};
  in.max_speed = o.max_speed;
  if (!o.trajectory.empty()) {
    if (absl::Status s = ApplyRunView(o, &in); !s.ok()) return s;
  }
  if (!o.scan.empty()) {
    absl::StatusOr<std::string> text = common::ReadFile(o.scan);
    if (!text.ok()) return text.status();
    absl::StatusOr<std::vector<float>> parsed = ParseRanges(*text, o.scan);
    if (!parsed.ok()) return parsed.status();
    in.scan.ranges = *std::move(parsed);
  }
  in.scan.layout.beams = static_cast<int>(in.scan.ranges.size());
  return in;
}

void PrintJson(const std::string& policy, const v1::PlanResponse& r) {
  const v1::Diagnostics& d = r.diagnostics();
  std::printf(
      "{\"policy\": %s, \"v\": %.6f, \"w\": %.6f, \"mode\": \"%s\", \"local_goal\": [%.6f, "
      "%.6f], \"collision_probability\": %.4f, \"planned_path\": %s, \"reason\": %s, "
      "\"compute_us\": %.1f, \"model_version\": %s, \"planner_state\": \"%s\"}\n",
      common::JsonString(policy).c_str(), r.cmd().v(), r.cmd().w(), ModeName(r.mode()),
      d.local_goal().x(), d.local_goal().y(), d.collision_probability(),
      d.planned_path() ? "true" : "false", common::JsonString(d.reason()).c_str(), r.compute_us(),
      common::JsonString(r.model_version()).c_str(), Hex(r.planner_state()).c_str());
}

void PrintText(const std::string& policy, const v1::PlanResponse& r) {
  const v1::Diagnostics& d = r.diagnostics();
  std::printf("%s: v %.3f m/s, w %.3f rad/s, mode %s%s%s\n", policy.c_str(), r.cmd().v(),
              r.cmd().w(), ModeName(r.mode()), d.reason().empty() ? "" : " - ", d.reason().c_str());
  std::printf("  local goal (%.3f, %.3f), collision probability %.3f, %.1f us, model %s\n",
              d.local_goal().x(), d.local_goal().y(), d.collision_probability(), r.compute_us(),
              r.model_version().c_str());
}

// Exits 2 for bad usage or a channel that cannot be made, 1 when the input cannot be read or
// the call fails.
int RunPlan(const PlanOptions& o) {
  if (o.scan.empty() && !o.open && o.trajectory.empty()) {
    return ReportError(
        kCommand,
        absl::InvalidArgumentError("give --scan FILE, --open, or --trajectory with --world"), 2);
  }
  if (!o.trajectory.empty() && o.world.empty()) {
    return ReportError(kCommand, absl::InvalidArgumentError("--trajectory needs --world"), 2);
  }
  absl::StatusOr<planning::PlanInput> in = MakePlanInput(o);
  if (!in.ok()) return ReportError(kCommand, in.status(), 1);
  v1::PlanRequest request;
  proto_convert::ToPlanRequest(o.policy, *in, &request);
  absl::StatusOr<PlannerClient> client = PlannerClient::Connect(o.server);
  if (!client.ok()) return ReportError(kCommand, client.status(), 2);
  absl::StatusOr<v1::PlanResponse> r = client->Plan(request, o.timeout);
  if (!r.ok()) return ReportError(kCommand, r.status(), 1);
  if (o.json) {
    PrintJson(o.policy, *r);
  } else {
    PrintText(o.policy, *r);
  }
  return 0;
}

}  // namespace

void RegisterPlan(CLI::App* app, int* exit_code) {
  CLI::App* cmd = app->add_subcommand(
      "plan",
      "One planning cycle through a server: a scan (from a text file of ranges, an open field,\n"
      "or a recorded evaluation run: --world W --trajectory T --time S re-creates what the\n"
      "robot saw then), a goal and a velocity in; the command, mode and diagnostics out");
  auto o = std::make_shared<PlanOptions>();
  AddServerOptions(cmd, &o->server);
  cmd->add_option("-p,--policy", o->policy, "Policy name (mirage policies lists them)")
      ->capture_default_str();
  auto* scan =
      cmd->add_option("--scan", o->scan, "Text file of ranges (m; 'inf' = no return; '#' comments)")
          ->check(CLI::ExistingFile);
  auto* open = cmd->add_flag("--open", o->open, "An open field instead: 720 beams with no return")
                   ->excludes(scan);
  auto* trajectory =
      cmd->add_option("--trajectory", o->trajectory,
                      "A run's trajectory from `mirage eval` (trajectories/world_NNN_seed_S.csv):\n"
                      "the scan, goal and velocity of the robot at --time in --world")
          ->check(CLI::ExistingFile)
          ->excludes(scan)
          ->excludes(open);
  cmd->add_option("--world", o->world, "The run's BARN world file (world_NNN.txt)")
      ->check(CLI::ExistingFile)
      ->needs(trajectory);
  cmd->add_option("--walls", o->walls,
                  "Containment walls file (default: WORLD's folder/../containment_walls.txt)")
      ->check(CLI::ExistingFile)
      ->needs(trajectory);
  cmd->add_option("--time", o->time, "Seconds into the run (the trajectory point at or before)")
      ->needs(trajectory);
  cmd->add_option("--angle-min", o->angle_min, "rad (default: UST-10LX)");
  cmd->add_option("--angle-increment", o->angle_increment, "rad (default: UST-10LX, 720 beams)");
  cmd->add_option("--range-min", o->range_min, "m")->capture_default_str();
  cmd->add_option("--range-max", o->range_max, "m")->capture_default_str();
  cmd->add_option("--goal", o->goal, "Goal x,y in the robot frame (m)")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--velocity", o->velocity, "Measured v,w (m/s, rad/s)")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--max-speed", o->max_speed, "Speed cap, m/s (0: the policy's own)");
  cmd->add_option("--timeout", o->timeout, "Deadline, seconds")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the response as JSON");
  cmd->callback([o, exit_code] { *exit_code = RunPlan(*o); });
}

}  // namespace mirage::client
