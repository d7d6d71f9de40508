#include "robot_bridge/replica_set.h"

#include <algorithm>
#include <atomic>

namespace mirage::robot_bridge {
namespace {

// Every channel of the process gets an id of its own: gRPC shares subchannels (connections)
// between channels with equal arguments, and a replacement channel must not inherit the old
// one's failed connection and its backoff.
int NextChannelId() {
  static std::atomic<int> next{1};
  return next.fetch_add(1);
}

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::nanoseconds(static_cast<int64_t>(s * 1e9));
}

}  // namespace

absl::StatusOr<std::unique_ptr<ReplicaSet>> ReplicaSet::Create(const PlannerLinkOptions& options) {
  if (options.servers.empty()) {
    return absl::InvalidArgumentError("the planner link needs at least one server address");
  }
  if (!(options.backoff_initial_s > 0.0) || options.backoff_max_s < options.backoff_initial_s) {
    return absl::InvalidArgumentError(
        "the planner link needs 0 < backoff_initial_s <= backoff_max_s");
  }
  std::unique_ptr<ReplicaSet> set(new ReplicaSet(options));
  for (const std::string& server : options.servers) {
    Replica replica;
    replica.target = server;
    if (absl::Status s = set->Connect(&replica); !s.ok()) return s;
    set->stats_.replicas.emplace_back().server = server;
    set->replicas_.push_back(std::move(replica));
  }
  return set;
}

absl::Status ReplicaSet::Connect(Replica* replica) const {
  client::ChannelOptions channel_options = options_.channel;
  channel_options.target = replica->target;
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
      client::MakeChannel(channel_options, NextChannelId());
  if (!channel.ok()) return channel.status();
  replica->channel = *std::move(channel);
  replica->made = Clock::now();
  // Start connecting now, in the background, so that the first cycle on this replica (maybe a
  // failover) does not also pay for the TCP and TLS handshakes.
  replica->channel->GetState(/*try_to_connect=*/true);
  replica->stub = v1::Planner::NewStub(replica->channel);
  return absl::OkStatus();
}

int ReplicaSet::Pick(const Round& round, int start, Clock::time_point now) const {
  const int n = size();
  for (int k = 0; k < n; ++k) {
    const int i = (start + k) % n;
    if (!round.tried[i] && !Down(i, now)) return i;
  }
  if (round.tried_down) return -1;
  int best = -1;
  for (int k = 0; k < n; ++k) {
    const int i = (start + k) % n;
    if (round.tried[i]) continue;
    if (best < 0 || replicas_[i].down_until < replicas_[best].down_until) best = i;
  }
  return best;
}

ReplicaSet::Clock::time_point ReplicaSet::AttemptDeadline(const Round& round, Clock::time_point now,
                                                          Clock::time_point deadline) const {
  int up = 0;
  int down = 0;
  for (int i = 0; i < size(); ++i) {
    if (round.tried[i]) continue;
    ++(Down(i, now) ? down : up);
  }
  const int attempts = std::max(1, up + (down > 0 && !round.tried_down ? 1 : 0));
  return now + (deadline - now) / attempts;
}

v1::Planner::Stub* ReplicaSet::BeginAttempt(int i, Round* round, Clock::time_point now) {
  if (Down(i, now)) round->tried_down = true;
  round->tried[i] = true;
  if (round->attempts++ > 0) ++stats_.retries;
  if (failed_last_ >= 0 && failed_last_ != i) {
    ++stats_.replicas[failed_last_].failovers;
    failed_last_ = -1;
  }
  ++stats_.replicas[i].attempts;
  retired_.erase(std::remove_if(retired_.begin(), retired_.end(),
                                [](const auto& channel) { return channel.use_count() == 1; }),
                 retired_.end());
  Replica& replica = replicas_[i];
  if (now - replica.made >= Seconds(replica.backoff_s) &&
      replica.channel->GetState(/*try_to_connect=*/false) == GRPC_CHANNEL_TRANSIENT_FAILURE) {
    // A failed TLS file read keeps the old channel: gRPC's own reconnect still applies to it.
    Replica fresh;
    fresh.target = replica.target;
    if (Connect(&fresh).ok()) {
      retired_.push_back(std::move(replica.channel));
      replica.channel = std::move(fresh.channel);
      replica.stub = std::move(fresh.stub);
      replica.made = fresh.made;
    }
  }
  return replica.stub.get();
}

int ReplicaSet::WaitForConnected(Clock::time_point deadline) const {
  // gRPC takes system_clock deadlines. One for all: the channels connect in parallel, so this
  // waits for the slowest at most.
  const auto until = std::chrono::system_clock::now() +
                     std::chrono::duration_cast<std::chrono::system_clock::duration>(
                         std::max(deadline - Clock::now(), Clock::duration::zero()));
  int connected = 0;
  for (const Replica& replica : replicas_) {
    if (replica.channel->WaitForConnected(until)) ++connected;
  }
  return connected;
}

void ReplicaSet::Answered(int i) {
  ++stats_.replicas[i].answered;
  replicas_[i].backoff_s = 0.0;
  replicas_[i].down_until = {};
  if (failed_last_ == i) failed_last_ = -1;
}

void ReplicaSet::Failed(int i, Clock::time_point now) {
  Replica& replica = replicas_[i];
  replica.backoff_s = replica.backoff_s == 0.0
                          ? options_.backoff_initial_s
                          : std::min(2.0 * replica.backoff_s, options_.backoff_max_s);
  replica.down_until = now + Seconds(replica.backoff_s);
  ++stats_.replicas[i].failures;
  failed_last_ = i;
}

PlannerLinkStats ReplicaSet::Stats(Clock::time_point now) const {
  PlannerLinkStats stats = stats_;
  for (int i = 0; i < size(); ++i) {
    stats.replicas[i].down = Down(i, now);
    stats.replicas[i].backoff_s = replicas_[i].backoff_s;
  }
  return stats;
}

}  // namespace mirage::robot_bridge
