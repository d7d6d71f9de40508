#include "client/commands/link_options.h"

#include "absl/strings/str_cat.h"

namespace mirage::client {

void AddLinkOptions(CLI::App* cmd, LinkOptions* o) {
  cmd->add_option("--link-mode", o->mode,
                  "A simulated link to the planner: none (called in the loop), sync (one request\n"
                  "per cycle within the deadline, else a stop), predictive (pipelined requests,\n"
                  "command horizons, the robot's own check) or auto (sync while the round trip\n"
                  "fits the deadline)")
      ->capture_default_str();
  cmd->add_option("--link-delay-ms", o->delay_ms, "One-way mean delay, ms")->capture_default_str();
  cmd->add_option("--link-jitter-ms", o->jitter_ms, "One-way delay spread, ms")
      ->capture_default_str();
  cmd->add_option("--link-jitter", o->jitter, "Delay distribution: normal, uniform, exponential")
      ->capture_default_str();
  cmd->add_option("--link-loss", o->loss, "Probability a message is lost, each way")
      ->capture_default_str();
  cmd->add_flag("--link-stream", o->stream,
                "In-order delivery; a loss is a retransmission after --link-retransmit-ms "
                "(TCP)");
  cmd->add_option("--link-retransmit-ms", o->retransmit_ms, "Retransmission timeout, ms")
      ->capture_default_str();
  cmd->add_option("--horizon-steps", o->horizon_steps, "Predictive: commands per answer")
      ->capture_default_str();
  cmd->add_option("--max-in-flight", o->max_in_flight, "Predictive: requests outstanding at once")
      ->capture_default_str();
  cmd->add_option("--deadline-fraction", o->deadline_fraction,
                  "Sync: an answer within this fraction of the period, else a stop")
      ->capture_default_str();
}

absl::Status ApplyLinkOptions(const LinkOptions& o, double period_s, eval::LinkSimConfig* link) {
  if (absl::Status st = eval::ParseLinkMode(o.mode, &link->mode); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--link-mode: ", st.message()));
  }
  const LinkOptions defaults;
  const bool shaped = o.delay_ms != defaults.delay_ms || o.jitter_ms != defaults.jitter_ms ||
                      o.loss != defaults.loss || o.stream;
  if (link->mode == eval::LinkMode::kNone && shaped) {
    return absl::InvalidArgumentError(
        "--link-delay-ms, --link-jitter-ms, --link-loss and --link-stream need a --link-mode "
        "(sync, predictive or auto)");
  }
  absl::StatusOr<sim::LinkConfig> one_way = sim::LinkFromMilliseconds(
      o.delay_ms, o.jitter_ms, o.jitter, o.loss, o.stream, o.retransmit_ms);
  if (!one_way.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--link-jitter: ", one_way.status().message()));
  }
  link->up = *one_way;
  link->down = *one_way;
  link->deadline_fraction = o.deadline_fraction;
  link->horizon.horizon_steps = o.horizon_steps;
  link->horizon.max_in_flight = o.max_in_flight;
  return link->Validate(period_s);
}

}  // namespace mirage::client
