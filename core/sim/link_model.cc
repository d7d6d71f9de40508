#include "core/sim/link_model.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace mirage::sim {
namespace {
constexpr double kMaxDelayS = 60.0;

bool WithinDelay(double s) { return s >= 0.0 && s <= kMaxDelayS; }
}  // namespace

absl::string_view JitterName(Jitter jitter) {
  switch (jitter) {
    case Jitter::kNormal:
      return "normal";
    case Jitter::kUniform:
      return "uniform";
    case Jitter::kExponential:
      return "exponential";
  }
  return "unknown";
}

absl::Status ParseJitter(absl::string_view name, Jitter* out) {
  for (Jitter j : {Jitter::kNormal, Jitter::kUniform, Jitter::kExponential}) {
    if (name == JitterName(j)) {
      *out = j;
      return absl::OkStatus();
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown jitter distribution '", name, "' (normal, uniform or exponential)"));
}

absl::Status LinkConfig::Validate() const {
  if (!WithinDelay(delay_s) || !WithinDelay(jitter_s) || !WithinDelay(retransmit_s)) {
    return absl::InvalidArgumentError(
        absl::StrCat("link delay, jitter and retransmit time must be in [0, ", kMaxDelayS,
                     "] s, got ", delay_s, ", ", jitter_s, ", ", retransmit_s));
  }
  if (!(loss >= 0.0 && loss < 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat("link loss must be in [0, 1), got ", loss));
  }
  return absl::OkStatus();
}

absl::StatusOr<LinkConfig> LinkFromMilliseconds(double delay_ms, double jitter_ms,
                                                absl::string_view jitter, double loss,
                                                bool in_order, double retransmit_ms) {
  LinkConfig c;
  c.delay_s = delay_ms / 1e3;
  c.jitter_s = jitter_ms / 1e3;
  if (absl::Status st = ParseJitter(jitter, &c.jitter); !st.ok()) return st;
  c.loss = loss;
  c.in_order = in_order;
  c.retransmit_s = retransmit_ms / 1e3;
  return c;
}

LinkModel::LinkModel(const LinkConfig& config, uint64_t seed) : config_(config), rng_(seed) {}

double LinkModel::Delay() {
  const double d = config_.delay_s, j = config_.jitter_s;
  if (j == 0.0) return d;
  double delay = d;
  switch (config_.jitter) {
    case Jitter::kNormal:
      delay = d + j * rng_.Normal();
      break;
    case Jitter::kUniform:
      delay = rng_.Uniform(d - j, d + j);
      break;
    case Jitter::kExponential: {
      double u = rng_.Uniform();
      while (u <= 0.0) u = rng_.Uniform();
      delay = d - j - j * std::log(u);
      break;
    }
  }
  return std::max(0.0, delay);
}

std::optional<double> LinkModel::Send(double sent_at) {
  double arrival = sent_at + Delay();
  bool lost = config_.loss > 0.0 && rng_.Bernoulli(config_.loss);
  if (!config_.in_order) {
    if (lost) return std::nullopt;
    return arrival;
  }
  // A lost segment is sent again after the retransmission timeout, which doubles with each
  // further loss (at most 16 tries are modelled; loss < 1 makes more vanishingly rare).
  double rto = config_.retransmit_s;
  for (int tries = 0; lost && tries < 16; ++tries) {
    arrival += rto;
    rto *= 2.0;
    lost = rng_.Bernoulli(config_.loss);
  }
  arrival = std::max(arrival, last_arrival_);
  last_arrival_ = arrival;
  return arrival;
}

DuplexLink::DuplexLink(const LinkConfig& up, const LinkConfig& down, uint64_t seed)
    : up_(up, common::Rng::DeriveSeed(seed, 101)),
      down_(down, common::Rng::DeriveSeed(seed, 102)) {}

std::optional<double> DuplexLink::Exchange(double sent_at) {
  const std::optional<double> at_planner = up_.Send(sent_at);
  if (!at_planner) return std::nullopt;
  return down_.Send(*at_planner);
}

}  // namespace mirage::sim
