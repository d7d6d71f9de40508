#ifndef MIRAGE_CLIENT_COMMANDS_LINK_OPTIONS_H_
#define MIRAGE_CLIENT_COMMANDS_LINK_OPTIONS_H_

#include <string>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "core/eval/link_loop.h"

namespace mirage::client {

// The --link-* flags: a simulated link between the robot and its planner, the same each way.
struct LinkOptions {
  std::string mode = "none";  // none, sync, predictive or auto
  double delay_ms = 0.0;      // one-way mean delay
  double jitter_ms = 0.0;     // spread of the one-way delay
  std::string jitter = "normal";
  double loss = 0.0;    // per message, each way
  bool stream = false;  // in order, a loss is a retransmission (gRPC over TCP)
  double retransmit_ms = 200.0;
  int horizon_steps = remote::HorizonClientConfig{}.horizon_steps;
  int max_in_flight = remote::HorizonClientConfig{}.max_in_flight;
  double deadline_fraction = 0.8;
};

void AddLinkOptions(CLI::App* cmd, LinkOptions* options);
// The link of 'options' into 'link'; InvalidArgument naming the flag for a bad value, and for
// link settings given with --link-mode none.
// 'period_s': the control period the horizon's steps take.
absl::Status ApplyLinkOptions(const LinkOptions& options, double period_s,
                              eval::LinkSimConfig* link);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_LINK_OPTIONS_H_
