#ifndef MIRAGE_CORE_SIM_LINK_MODEL_H_
#define MIRAGE_CORE_SIM_LINK_MODEL_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/rng.h"

namespace mirage::sim {

// How the one-way delay varies around its mean.
enum class Jitter {
  kNormal,       // Gaussian, 'jitter_s' standard deviation (cut at zero delay)
  kUniform,      // uniform in [delay - jitter_s, delay + jitter_s] (cut at zero)
  kExponential,  // delay - jitter_s plus an exponential of mean jitter_s: a long tail
};
absl::string_view JitterName(Jitter jitter);
// "normal", "uniform" or "exponential"; InvalidArgument otherwise.
absl::Status ParseJitter(absl::string_view name, Jitter* out);

// One direction of a network link between the robot and the planner, in simulation time.
struct LinkConfig {
  double delay_s = 0.0;   // mean one-way delay
  double jitter_s = 0.0;  // spread of the delay (see Jitter)
  Jitter jitter = Jitter::kNormal;
  double loss = 0.0;  // probability that a message is lost
  // Datagram (false): every message on its own, so jitter reorders them and a loss is a loss.
  // Stream (true, as gRPC over TCP): messages arrive in order (one waits for those before it)
  // and a lost segment is sent again after 'retransmit_s' - a stall, not a loss.
  bool in_order = false;
  double retransmit_s = 0.2;  // Linux's minimum TCP retransmission timeout

  // InvalidArgument unless delays and jitter are finite and >= 0 (at most 60 s), loss in [0, 1).
  absl::Status Validate() const;
  bool Ideal() const { return delay_s == 0.0 && jitter_s == 0.0 && loss == 0.0; }
};

// A link direction in the units of the --link-* flags (`mirage eval`, `mirage-bridge`):
// milliseconds and a jitter name. Only the name is checked here (ParseJitter's error); the
// values are LinkConfig::Validate's to judge.
absl::StatusOr<LinkConfig> LinkFromMilliseconds(double delay_ms, double jitter_ms,
                                                absl::string_view jitter, double loss,
                                                bool in_order, double retransmit_ms);

// A seeded link direction: the same seed and sends give the same arrivals on every machine.
class LinkModel {
 public:
  LinkModel(const LinkConfig& config, uint64_t seed);
  // When a message sent at 'sent_at' arrives, or nullopt when it is lost. Sends must come in
  // time order (a stream link keeps its order from them).
  std::optional<double> Send(double sent_at);
  const LinkConfig& config() const { return config_; }

 private:
  double Delay();

  LinkConfig config_;
  common::Rng rng_;
  double last_arrival_ = 0.0;  // stream links: nothing arrives before this
};

// Both directions of a link between the robot and its planner, each seeded from one seed (the
// episode's): the same seed and sends give the same round trips in `mirage eval` and in the
// bridge's simulated network.
class DuplexLink {
 public:
  DuplexLink(const LinkConfig& up, const LinkConfig& down, uint64_t seed);
  // When the answer to a request sent at 'sent_at' is back at the robot (the planner answering
  // at once on arrival), or nullopt when the request or its answer is lost. Sends must come in
  // time order.
  std::optional<double> Exchange(double sent_at);
  const LinkConfig& up() const { return up_.config(); }
  const LinkConfig& down() const { return down_.config(); }

 private:
  LinkModel up_, down_;
};

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_LINK_MODEL_H_
