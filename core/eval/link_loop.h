#ifndef MIRAGE_CORE_EVAL_LINK_LOOP_H_
#define MIRAGE_CORE_EVAL_LINK_LOOP_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/remote/horizon_client.h"
#include "core/sim/link_model.h"

namespace mirage::eval {

// How the robot reaches its planner in an evaluation (docs/remote_planning.md).
enum class LinkMode {
  kNone,        // the planner is called in the loop: no link at all
  kSync,        // one request per cycle, answered within deadline_fraction x period or a stop
  kPredictive,  // pipelined requests planned for when they apply, command horizons, onboard check
  kAuto,        // sync while the expected round trip fits the deadline, predictive beyond it
};
absl::string_view LinkModeName(LinkMode mode);
// "none", "sync", "predictive" or "auto"; InvalidArgument otherwise.
absl::Status ParseLinkMode(absl::string_view name, LinkMode* out);

// A link between the simulated robot and its planner, in simulation time: each direction a
// seeded LinkModel; the planner answers at once (simulation time stands still while it plans),
// so only the link's delays count and the figures do not depend on the machine.
struct LinkSimConfig {
  LinkMode mode = LinkMode::kNone;
  sim::LinkConfig up;                   // robot -> planner
  sim::LinkConfig down;                 // planner -> robot
  double deadline_fraction = 0.8;       // kSync: the bridge's deadline
  remote::HorizonClientConfig horizon;  // kPredictive (its period is the control period's)
  // InvalidArgument naming the field unless both directions and the horizon (with the control
  // period 'period_s') are valid and deadline_fraction is in (0, 1].
  absl::Status Validate(double period_s = 0.05) const;
};

// What the link did in one run.
struct LinkStats {
  int requests = 0;           // sent
  int lost = 0;               // requests or answers the link lost
  int late = 0;               // kSync: answers past the deadline (a stop)
  int dropped = 0;            // kPredictive: answers too old, reordered or abandoned
  int horizon_stops = 0;      // kPredictive: cycles with no horizon covering now (zero command)
  int onboard_slowed = 0;     // cycles whose command the robot's check slowed
  int onboard_stopped = 0;    // cycles whose command the robot's check turned or stopped
  int predictive_cycles = 0;  // cycles run in predictive mode (kAuto: how often it switched on)
  double rtt_p50_ms = 0.0;    // measured round trips (answers that arrived)
  double rtt_p99_ms = 0.0;
};

}  // namespace mirage::eval

#endif  // MIRAGE_CORE_EVAL_LINK_LOOP_H_
