#ifndef MIRAGE_ROBOT_BRIDGE_REPLICA_SET_H_
#define MIRAGE_ROBOT_BRIDGE_REPLICA_SET_H_

#include <grpcpp/channel.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "mirage/v1/planner_service.grpc.pb.h"
#include "robot_bridge/planner_link.h"

namespace mirage::robot_bridge {

// The replicas of a PlannerLink: a channel and stub each, their backoff, the choice of the
// replica for each attempt of a request, and the counters. Single-threaded, as the link.
class ReplicaSet {
 public:
  using Clock = std::chrono::steady_clock;

  // The replicas one request has tried so far.
  struct Round {
    explicit Round(size_t n) : tried(n, false) {}
    std::vector<bool> tried;
    bool tried_down = false;  // one replica that was backing off was tried (the last resort)
    int attempts = 0;
  };

  // One channel per server (connecting in the background, never blocking); MakeChannel's
  // errors, InvalidArgument without servers.
  static absl::StatusOr<std::unique_ptr<ReplicaSet>> Create(const PlannerLinkOptions& options);

  int size() const { return static_cast<int>(replicas_.size()); }
  const std::string& target(int i) const { return replicas_[i].target; }

  // The replica for the next attempt of 'round', the round-robin starting at 'start': the first
  // one not tried yet and not backing off; else, once per round, the untried one whose backoff
  // ends first; -1 when there is none.
  int Pick(const Round& round, int start, Clock::time_point now) const;

  // The attempt deadline for Pick's replica: the time left shared equally among the attempts
  // the round may still make (the replicas that are up, plus one for the last resort).
  Clock::time_point AttemptDeadline(const Round& round, Clock::time_point now,
                                    Clock::time_point deadline) const;

  // Before an attempt on 'i': records it in 'round' and the counters, and replaces a channel in
  // TRANSIENT_FAILURE by a fresh one once the replica's backoff has passed since the channel was
  // made, so a restarted server is reached after our backoff rather than gRPC's own reconnect
  // backoff (1 s growing to 120 s). Earlier (a last resort), the failed channel answers at once.
  v1::Planner::Stub* BeginAttempt(int i, Round* round, Clock::time_point now);

  // Waits for every channel to be READY, until 'deadline'; how many are.
  int WaitForConnected(Clock::time_point deadline) const;

  // 'i' answered: up again, backoff reset.
  void Answered(int i);
  // 'i' failed (UNAVAILABLE, no answer in time, stream lost): skipped for its backoff, which
  // doubles from backoff_initial_s up to backoff_max_s with every failure in a row.
  void Failed(int i, Clock::time_point now);

  PlannerLinkStats& counters() { return stats_; }
  PlannerLinkStats Stats(Clock::time_point now) const;

 private:
  struct Replica {
    std::string target;
    std::shared_ptr<grpc::Channel> channel;
    std::unique_ptr<v1::Planner::Stub> stub;
    Clock::time_point made{};  // when the channel was made
    Clock::time_point down_until{};
    double backoff_s = 0.0;
  };

  explicit ReplicaSet(const PlannerLinkOptions& options) : options_(options) {}
  absl::Status Connect(Replica* replica) const;
  bool Down(int i, Clock::time_point now) const { return replicas_[i].down_until > now; }

  PlannerLinkOptions options_;
  std::vector<Replica> replicas_;
  // Replaced channels that a closing stream session may still hold: let go of here, on the
  // link's thread, once nothing else holds them (see SessionCount).
  std::vector<std::shared_ptr<grpc::Channel>> retired_;
  PlannerLinkStats stats_;
  int failed_last_ = -1;  // the replica that failed last, until the link moves on from it
};

}  // namespace mirage::robot_bridge

#endif  // MIRAGE_ROBOT_BRIDGE_REPLICA_SET_H_
