#ifndef MIRAGE_ROBOT_BRIDGE_PLANNER_LINK_H_
#define MIRAGE_ROBOT_BRIDGE_PLANNER_LINK_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/service/channel.h"
#include "mirage/v1/planner_service.pb.h"

namespace mirage::robot_bridge {

// How the bridge reaches its planning servers.
struct PlannerLinkOptions {
  std::vector<std::string> servers;  // host:port of each replica (at least one)
  client::ChannelOptions channel;    // TLS files and keepalive (its target is ignored)
  bool stream = false;               // one PlanStream session per server instead of unary Plan
  double backoff_initial_s = 0.05;   // a server that failed is skipped this long, doubling...
  double backoff_max_s = 2.0;        // ...up to this, and retried when it has passed
  double connect_timeout_s = 2.0;    // the bridge waits this long for the connections at start
};

// Counters of one replica since the link was made, for the bridge's log.
struct ReplicaStats {
  std::string server;
  int64_t attempts = 0;    // requests sent to it (unary calls, or messages on a stream)
  int64_t answered = 0;    // of those, answered
  int64_t failures = 0;    // times it was marked down: UNAVAILABLE, no answer in time, stream lost
  int64_t failovers = 0;   // times the link then moved on to another replica
  int64_t sessions = 0;    // PlanStream sessions opened on it (stream mode)
  bool down = false;       // backing off now: skipped while another replica is up
  double backoff_s = 0.0;  // the current backoff; 0 once it answers again
};

struct PlannerLinkStats {
  int64_t requests = 0;                // Plan() calls
  int64_t retries = 0;                 // attempts after a request's first one
  int64_t failed = 0;                  // Plan() calls that returned an error
  std::vector<ReplicaStats> replicas;  // in the order of PlannerLinkOptions::servers
};

// The bridge's connection to a set of planning server replicas. Each Plan() goes to the next
// healthy replica (round-robin; a stream session stays on its replica while it works). A replica
// that answers UNAVAILABLE (down, draining, unreachable) or does not answer in time is marked
// down with exponential backoff and the request is retried on the next one, as long as the
// deadline allows; every other error (INVALID_ARGUMENT, NOT_FOUND, ...) is the answer. Each
// attempt gets an equal share of the time left among the replicas it may still try, so one
// silent replica costs a part of a cycle, not the cycle. While every replica backs off, the one
// whose backoff ends first is tried. Servers are stateless, so any replica can take any cycle
// (the planner state travels in the request). Not thread-safe: one control loop uses it.
class PlannerLink {
 public:
  virtual ~PlannerLink() = default;

  // InvalidArgument for no servers; TLS file errors from MakeChannel.
  static absl::StatusOr<std::unique_ptr<PlannerLink>> Create(const PlannerLinkOptions& options);

  // One control cycle's request, answered before 'deadline' or DEADLINE_EXCEEDED (or the last
  // replica's error). Never blocks past the deadline.
  virtual absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request,
                                                std::chrono::steady_clock::time_point deadline) = 0;

  // Waits until every replica's connection is up (TCP, HTTP/2 and TLS handshakes done) or the
  // deadline has passed; the number of replicas connected. For the start, before the robot is
  // driven: the first cycle then does not pay for the handshakes within its deadline.
  virtual int WaitForConnected(std::chrono::steady_clock::time_point deadline) = 0;

  // The replica that answered the last successful Plan() ("" before any).
  virtual std::string last_server() const = 0;

  virtual PlannerLinkStats stats() const = 0;
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_PLANNER_LINK_H_
