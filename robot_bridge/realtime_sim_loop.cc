#include "robot_bridge/realtime_sim_loop.h"

#include <cmath>
#include <cstdio>
#include <thread>
#include <utility>

#include "core/sim/barn_paths.h"

namespace mirage::robot_bridge {
namespace {

std::chrono::steady_clock::duration Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace

RealtimeSimLoop::RealtimeSimLoop(const RealtimeSimOptions& options, sim::BarnWorld world,
                                 const sim::EpisodeConfig& config)
    : options_(options), config_(config), episode_(std::move(world), config) {}

absl::StatusOr<std::unique_ptr<RealtimeSimLoop>> RealtimeSimLoop::Create(
    const RealtimeSimOptions& options) {
  if (!(options.rate_hz >= 1.0 && options.rate_hz <= 200.0)) {
    return absl::InvalidArgumentError("the rate must be in [1, 200] Hz");
  }
  if (!(options.cmd_timeout_s > 0.0 && std::isfinite(options.cmd_timeout_s))) {
    return absl::InvalidArgumentError("the command timeout must be positive");
  }
  absl::StatusOr<std::string> world_path = sim::ResolveBarnWorld(options.world);
  if (!world_path.ok()) return world_path.status();
  const std::string walls = options.walls.empty() ? sim::WallsBeside(*world_path) : options.walls;
  absl::StatusOr<sim::BarnWorld> world = sim::LoadBarnWorld(*world_path, walls);
  if (!world.ok()) return world.status();
  sim::EpisodeConfig config;
  config.control_period = 1.0 / options.rate_hz;
  config.seed = options.seed;
  if (absl::Status s = proto_convert::ApplySimModel(options.sim_model, &config); !s.ok()) return s;
  if (absl::Status s = config.Validate(); !s.ok()) return s;
  return std::unique_ptr<RealtimeSimLoop>(new RealtimeSimLoop(options, *std::move(world), config));
}

void RealtimeSimLoop::OnCommand(const robot::Twist& cmd) {
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  command_ = std::isfinite(cmd.v) && std::isfinite(cmd.w) ? cmd : robot::Twist{};
  received_ = now;
  ++commands_;
}

int64_t RealtimeSimLoop::commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

robot::Twist RealtimeSimLoop::HeldCommand(Clock::time_point now, bool* any) const {
  std::lock_guard<std::mutex> lock(mutex_);
  *any = commands_ > 0;
  return now - received_ <= Seconds(options_.cmd_timeout_s) ? command_ : robot::Twist{};
}

void RealtimeSimLoop::Run(const std::function<bool()>& keep_going,
                          const std::function<void()>& poll,
                          const std::function<void(const sim::Observation&)>& publish) {
  const Clock::duration period = Seconds(config_.control_period);
  bool started = false;
  Clock::time_point next = Clock::now();
  while (keep_going()) {
    if (poll) poll();
    bool any = false;
    const robot::Twist command = HeldCommand(Clock::now(), &any);
    started = started || any;
    if (started) {
      episode_.Step(command);
      if (episode_.done()) break;
    }
    publish(episode_.Observe());
    next += period;
    const Clock::time_point now = Clock::now();
    if (now > next + period) {  // more than a period late: skip ahead instead of rushing
      ++overruns_;
      next = now;
    }
    std::this_thread::sleep_until(next);
  }
}

absl::Status RealtimeSimLoop::Report(const char* program) {
  const sim::EpisodeResult& r = episode_.result();
  const int index = world().index;
  if (!episode_.done()) {
    std::printf("%s: world %d: stopped before the end (t %.2f s, %lld commands)\n", program, index,
                episode_.t(), static_cast<long long>(commands()));
    std::fflush(stdout);
    exit_code_ = 4;
    return absl::OkStatus();
  }
  const char* outcome = r.success ? "reached the goal" : r.collision ? "collided" : "timed out";
  std::printf(
      "%s: world %d: %s in %.2f s (BARN time), score %.4f (4-8 clip: %.4f); "
      "%d steps, %lld commands, %lld overruns\n",
      program, index, outcome, r.time, r.score, r.score_4_8, r.steps,
      static_cast<long long>(commands()), static_cast<long long>(overruns_));
  if (!options_.trajectory_out.empty()) {
    if (absl::Status s = sim::WriteTrajectoryCsv(options_.trajectory_out, r.trajectory); !s.ok()) {
      return s;
    }
    std::printf("  trajectory: %s\n", options_.trajectory_out.c_str());
  }
  std::fflush(stdout);
  exit_code_ = r.success ? 0 : r.collision ? 2 : 3;
  return absl::OkStatus();
}

}  // namespace mirage::robot_bridge
