#ifndef MIRAGE_ROBOT_BRIDGE_REQUEST_POOL_H_
#define MIRAGE_ROBOT_BRIDGE_REQUEST_POOL_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "mirage/v1/planner_service.pb.h"

namespace mirage::robot_bridge {

// Where the new link's pipelined requests go and their answers come back from, on the robot's
// clock (docs/remote_planning.md): the servers over the real network (AsyncPlanner), or over a
// simulated network in front of the simulated robot (SimulatedNetwork). The control loop submits
// and polls without waiting for the network.
class RequestPool {
 public:
  // An answer (or error) that reached the robot.
  struct Answer {
    uint64_t id = 0;
    absl::StatusOr<v1::PlanResponse> response;
    std::string server;       // the replica that answered
    double arrived_at = 0.0;  // robot time it reached the robot (at most the Poll's 'now')
  };

  virtual ~RequestPool() = default;

  // Sends 'request' (numbered 'id' by the caller) at robot time 'now'; it is of no use after
  // 'life_s' seconds. False, and nothing sent, when no more can be in flight.
  virtual bool Submit(uint64_t id, v1::PlanRequest request, double now, double life_s) = 0;
  // The answers that reached the robot by robot time 'now' since the last call, in the order
  // they arrived.
  virtual std::vector<Answer> Poll(double now) = 0;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_REQUEST_POOL_H_
