#include "core/eval/link_loop.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/percentile.h"
#include "core/common/rng.h"
#include "core/eval/navigation_feed.h"
#include "core/remote/auto_switch.h"
#include "core/remote/plan_ahead.h"

namespace mirage::eval {

absl::string_view LinkModeName(LinkMode mode) {
  switch (mode) {
    case LinkMode::kNone:
      return "none";
    case LinkMode::kSync:
      return "sync";
    case LinkMode::kPredictive:
      return "predictive";
    case LinkMode::kAuto:
      return "auto";
  }
  return "unknown";
}

absl::Status ParseLinkMode(absl::string_view name, LinkMode* out) {
  for (LinkMode m : {LinkMode::kNone, LinkMode::kSync, LinkMode::kPredictive, LinkMode::kAuto}) {
    if (name == LinkModeName(m)) {
      *out = m;
      return absl::OkStatus();
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown link mode '", name, "' (none, sync, predictive or auto)"));
}

absl::Status LinkSimConfig::Validate(double period_s) const {
  if (absl::Status st = up.Validate(); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("link up: ", st.message()));
  }
  if (absl::Status st = down.Validate(); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("link down: ", st.message()));
  }
  if (!(deadline_fraction > 0.0 && deadline_fraction <= 1.0)) {
    return absl::InvalidArgumentError("link deadline_fraction must be in (0, 1]");
  }
  if (mode != LinkMode::kPredictive && mode != LinkMode::kAuto) return absl::OkStatus();
  remote::HorizonClientConfig h = horizon;
  h.period_s = period_s;
  return h.Validate();
}

namespace {

// An answer on its way back to the robot.
struct Answer {
  uint64_t id = 0;
  double arrival = 0.0;
  std::vector<robot::Twist> horizon;
  std::string state;
  std::vector<std::string> step_states;
};

// One run over a simulated link: the episode stepped a period at a time, the requests and
// answers crossing the link models in simulation time.
class LinkRun {
 public:
  LinkRun(const sim::BarnWorld& world, const planning::Planner& planner,
          const ClosedLoopConfig& config, uint64_t seed, RunRecord* record)
      : planner_(planner),
        config_(config),
        record_(record),
        episode_(world, EpisodeConfig(config, seed)),
        feed_(world, config, config.episode.lidar, record),
        link_(config.link.up, config.link.down, seed),
        client_(HorizonConfig(config)),
        auto_switch_(config.link.deadline_fraction * config.episode.control_period) {}

  void Run() {
    while (!episode_.done()) {
      const sim::Observation& obs = episode_.Observe();
      planning::PlanInput& input = feed_.Update(obs);
      if (Predictive()) {
        ++record_->link.predictive_cycles;
        PredictiveCycle(obs.t, &input);
      } else {
        SyncCycle(obs.t, &input);
      }
    }
    record_->result = episode_.result();
    record_->link.rtt_p50_ms = 1e3 * common::Percentile(&rtts_, 50.0);
    record_->link.rtt_p99_ms = 1e3 * common::Percentile(&rtts_, 99.0);
  }

  std::vector<double>* compute_us() { return feed_.compute_us(); }

 private:
  static sim::EpisodeConfig EpisodeConfig(const ClosedLoopConfig& config, uint64_t seed) {
    sim::EpisodeConfig e = config.episode;
    e.seed = seed;
    return e;
  }
  static remote::HorizonClientConfig HorizonConfig(const ClosedLoopConfig& config) {
    remote::HorizonClientConfig h = config.link.horizon;
    h.period_s = config.episode.control_period;
    h.limits = config.episode.limits;
    return h;
  }
  double Deadline() const {
    return config_.link.deadline_fraction * config_.episode.control_period;
  }
  // kAuto switches as the bridge does (remote::AutoSwitch).
  bool Predictive() const {
    return config_.link.mode == LinkMode::kPredictive ||
           (config_.link.mode == LinkMode::kAuto && auto_switch_.Predictive());
  }
  // The round trip of a request sent at 't' (nullopt: the link lost it one way or the other).
  std::optional<double> RoundTrip(double t) {
    ++record_->link.requests;
    const std::optional<double> back = link_.Exchange(t);
    if (!back) {
      ++record_->link.lost;
      return std::nullopt;
    }
    const double rtt = *back - t;
    rtts_.push_back(rtt);
    return rtt;
  }

  // The old link: the answer must come within the deadline; until it does the robot goes on
  // with the last command, a late or lost one is a stop (and the next request starts afresh).
  // kAuto learns what the bridge can: an answer's round trip, or that the deadline passed.
  void SyncCycle(double t, planning::PlanInput* input) {
    const std::optional<double> rtt = RoundTrip(t);
    auto switch_at = [&](double s) { return episode_.SubstepAt(s); };
    if (rtt && *rtt <= Deadline()) {
      auto_switch_.OnAnswer(*rtt);
    } else {
      auto_switch_.OnMiss(Deadline());
    }
    if (!rtt || *rtt > Deadline()) {
      if (rtt) ++record_->link.late;
      input->state.clear();
      Drive(switch_at(Deadline()), robot::Twist{});
      return;
    }
    absl::StatusOr<planning::PlanOutput> out = feed_.Timed([&] { return planner_.Plan(*input); });
    NavigationFeed::CheckFinite(&out);
    feed_.Count(out, t);
    if (!out.ok()) {
      input->state.clear();
      Drive(switch_at(*rtt), robot::Twist{});
      return;
    }
    input->state = std::move(out->state);
    Drive(switch_at(*rtt), out->cmd);
  }

  // The new link: answers that arrived by now join the schedule, the robot plays its step for
  // now through the onboard check, and a request goes out if a slot is free.
  void PredictiveCycle(double t, planning::PlanInput* input) {
    std::sort(answers_.begin(), answers_.end(),
              [](const Answer& a, const Answer& b) { return a.arrival < b.arrival; });
    size_t delivered = 0;
    for (; delivered < answers_.size() && answers_[delivered].arrival <= t + 1e-12; ++delivered) {
      const Answer& a = answers_[delivered];
      if (!client_.OnAnswer(a.id, a.arrival, a.horizon, a.state, a.step_states)) {
        ++record_->link.dropped;
      }
    }
    answers_.erase(answers_.begin(), answers_.begin() + static_cast<long>(delivered));

    const remote::Play play = client_.PlayAt(t, input->scan, input->velocity);
    if (!play.from_horizon) ++record_->link.horizon_stops;
    if (play.checked.verdict == remote::Verdict::kSlowed) ++record_->link.onboard_slowed;
    if (play.checked.verdict == remote::Verdict::kTurning ||
        play.checked.verdict == remote::Verdict::kStopped) {
      ++record_->link.onboard_stopped;
    }
    if (client_.CanSend(t)) Request(t, input);
    Drive(0, play.cmd);
  }

  void Request(double t, planning::PlanInput* input) {
    const remote::PendingRequest request = client_.Send(t);
    const std::optional<double> rtt = RoundTrip(t);
    if (!rtt) return;  // the client abandons it when its horizon is over
    input->state = request.state;
    absl::StatusOr<remote::PlanAheadOutput> out =
        feed_.Timed([&] { return remote::PlanAhead(planner_, *input, request.lookahead); });
    absl::StatusOr<planning::PlanOutput> first =
        out.ok() ? absl::StatusOr<planning::PlanOutput>(out->first) : out.status();
    for (const robot::Twist& c : out.ok() ? out->horizon : std::vector<robot::Twist>{}) {
      if (!(std::isfinite(c.v) && std::isfinite(c.w))) first = absl::InternalError("non-finite");
    }
    NavigationFeed::CheckFinite(&first);
    feed_.Count(first, t);
    if (!first.ok()) {
      client_.OnFailure(request.id);
      return;
    }
    answers_.push_back({request.id, t + *rtt, out->horizon, out->first.state, out->states});
  }

  void Drive(int switch_substep, const robot::Twist& cmd) {
    episode_.Step(last_, switch_substep, cmd);
    last_ = cmd;
  }

  const planning::Planner& planner_;
  const ClosedLoopConfig& config_;
  RunRecord* record_;
  sim::Episode episode_;
  NavigationFeed feed_;
  sim::DuplexLink link_;
  remote::HorizonClient client_;
  remote::AutoSwitch auto_switch_;  // kAuto: the old link's round trips
  std::vector<Answer> answers_;
  std::vector<double> rtts_;
  robot::Twist last_;
};

}  // namespace

RunRecord RunOverLink(const sim::BarnWorld& world, const planning::Planner& planner,
                      const ClosedLoopConfig& config, uint64_t seed) {
  RunRecord record;
  record.world = world.index;
  record.seed = seed;
  LinkRun run(world, planner, config, seed, &record);
  run.Run();
  FinishRecord(run.compute_us(), &record);
  return record;
}

}  // namespace mirage::eval
