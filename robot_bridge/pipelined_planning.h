#ifndef MIRAGE_ROBOT_BRIDGE_PIPELINED_PLANNING_H_
#define MIRAGE_ROBOT_BRIDGE_PIPELINED_PLANNING_H_

#include <cstdint>
#include <string>

#include "core/planning/planner.h"
#include "core/remote/horizon_client.h"
#include "mirage/v1/planner_service.pb.h"
#include "robot_bridge/request_pool.h"

namespace mirage::robot_bridge {

// What one cycle of the new link gives the control loop.
struct PipelinedCycle {
  bool has_command = false;  // false: no horizon covers now (none yet, ran out): a stop
  robot::Twist cmd;          // checked by the robot's own check
  remote::Verdict verdict = remote::Verdict::kPassed;
  v1::Mode mode = v1::MODE_UNSPECIFIED;  // the server's mode of the horizon playing
  std::string server;                    // the replica whose horizon is playing
  std::string reason;                    // when !has_command: why
  int answers = 0;                       // answers that arrived this cycle (accepted or not)
  int errors = 0;                        // requests that failed this cycle
  double rtt_ms = 0.0;                   // the newest arrived answer's own round trip (0: none)
};

// The bridge's side of the new link (docs/remote_planning.md): remote::HorizonClient on robot
// time, its requests through a RequestPool (the real network, or a simulated one). Each cycle
// collects the answers that arrived, plays the newest horizon's step for now through the onboard
// check, and sends the next request when a slot is free - never waiting for the network. Not
// thread-safe: one control loop uses it.
class PipelinedPlanning {
 public:
  // 'pool' must outlive this; 'config' must be valid (its period the control period).
  PipelinedPlanning(const remote::HorizonClientConfig& config, RequestPool* pool);

  // One cycle at robot time 't' (seconds, the robot's clock) with the newest valid 'scan' and
  // its age (how long before 't' it was taken) and the measured velocity (for the prediction
  // and the onboard check); 't' is snapped to the grid of periods of the first cycle, so a
  // loop woken a little early or late still meets its horizons' steps;
  // 'request' is this cycle's PlanRequest (scan, goal, path, velocity): its lookahead and
  // planner state are filled here before it is sent.
  PipelinedCycle Cycle(double t, const planning::Scan& scan, double scan_age_s,
                       const robot::Twist& measured, v1::PlanRequest* request);
  // Forgets the horizons and the planner state (a new goal, a safety stop).
  void Reset();
  const remote::HorizonClient& client() const { return client_; }

 private:
  void Collect(double t, PipelinedCycle* out);
  void Send(double t, double scan_age_s, v1::PlanRequest* request);

  remote::HorizonClient client_;
  RequestPool* pool_;
  v1::Mode mode_ = v1::MODE_UNSPECIFIED;  // of the newest accepted answer
  std::string server_;
  std::string last_error_;
  double origin_ = 0.0;  // the first cycle's time: the period grid
  bool started_ = false;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_PIPELINED_PLANNING_H_
