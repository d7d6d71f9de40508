#ifndef MIRAGE_ROBOT_BRIDGE_SIMULATED_NETWORK_H_
#define MIRAGE_ROBOT_BRIDGE_SIMULATED_NETWORK_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/sim/link_model.h"
#include "mirage/v1/planner_service.pb.h"
#include "robot_bridge/planner_link.h"
#include "robot_bridge/request_pool.h"

namespace mirage::robot_bridge {

// What the simulated network did in one run.
struct NetworkStats {
  int64_t requests = 0;  // sent into it
  int64_t lost = 0;      // requests or answers it lost
  int64_t late = 0;      // answers past the deadline (sync: a stop) or their horizon
};

// A network between the bridge and its servers in the simulated robot's time, both ways a
// seeded sim::LinkModel (`mirage eval --link-*`'s, seeded the same way from the episode's seed):
// a request sent at robot time t reaches the robot's side again at t + the link's round trip,
// or is lost. The real server answers in between while simulation time stands still - the
// simulated robot waits for it, up to 'wait_s' of wall time - so only the link's delays count
// and a run gives the same commands on every machine, as the evaluation over the same link
// does. Not thread-safe: the control loop's thread only.
class SimulatedNetwork : public RequestPool {
 public:
  // What one sync request came to.
  struct Exchange {
    std::optional<double> arrives_at;  // robot time; nullopt: lost on the way or back
    absl::StatusOr<v1::PlanResponse> response = absl::UnavailableError("not sent");
    std::string server;
  };

  // 'link' (the servers) must outlive this; 'wait_s' > 0.
  SimulatedNetwork(const sim::LinkConfig& up, const sim::LinkConfig& down, uint64_t seed,
                   PlannerLink* link, double wait_s);

  // The old link's request at robot time 'now': sent to the server unless the network loses it
  // or its answer, or the answer would be back only after 'deadline_s' (then arrives_at says
  // when, and the response is DeadlineExceeded, as the bridge would see it).
  Exchange Call(const v1::PlanRequest& request, double now, double deadline_s);

  // The new link's: planned at once, held until its simulated arrival. A lost one, and one
  // that would be back only after 'life_s' (the server drops it), is never answered: the
  // horizon client abandons it when its horizon is over.
  bool Submit(uint64_t id, v1::PlanRequest request, double now, double life_s) override;
  std::vector<Answer> Poll(double now) override;

  const NetworkStats& stats() const { return stats_; }
  const sim::DuplexLink& link() const { return duplex_; }

 private:
  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request, std::string* server);

  sim::DuplexLink duplex_;
  PlannerLink* link_;
  double wait_s_;
  std::vector<Answer> on_the_way_;  // the new link's answers not yet arrived
  NetworkStats stats_;
};

// "50 ms one way (normal jitter 10 ms), 1 % loss, in order (retransmit 200 ms)", or "ideal".
std::string DescribeNetwork(const sim::LinkConfig& one_way);

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_SIMULATED_NETWORK_H_
