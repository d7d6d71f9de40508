#include "robot_bridge/simulated_network.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace mirage::robot_bridge {

SimulatedNetwork::SimulatedNetwork(const sim::LinkConfig& up, const sim::LinkConfig& down,
                                   uint64_t seed, PlannerLink* link, double wait_s)
    : duplex_(up, down, seed), link_(link), wait_s_(wait_s) {}

absl::StatusOr<v1::PlanResponse> SimulatedNetwork::Plan(const v1::PlanRequest& request,
                                                        std::string* server) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(wait_s_));
  absl::StatusOr<v1::PlanResponse> response = link_->Plan(request, deadline);
  if (response.ok()) *server = link_->last_server();
  return response;
}

SimulatedNetwork::Exchange SimulatedNetwork::Call(const v1::PlanRequest& request, double now,
                                                  double deadline_s) {
  ++stats_.requests;
  Exchange out;
  out.arrives_at = duplex_.Exchange(now);
  if (!out.arrives_at) {
    ++stats_.lost;
    out.response = absl::DeadlineExceededError("the simulated network lost the request or answer");
    return out;
  }
  const double rtt = *out.arrives_at - now;
  if (rtt > deadline_s) {
    ++stats_.late;
    out.response = absl::DeadlineExceededError(absl::StrFormat(
        "the simulated network's round trip %.1f ms is past the deadline", 1e3 * rtt));
    return out;
  }
  out.response = Plan(request, &out.server);
  return out;
}

bool SimulatedNetwork::Submit(uint64_t id, v1::PlanRequest request, double now, double life_s) {
  ++stats_.requests;
  const std::optional<double> back = duplex_.Exchange(now);
  if (!back) {
    ++stats_.lost;
    return true;  // sent, and never answered
  }
  if (*back - now > life_s) {  // the server would drop it: never answered, as if lost
    ++stats_.late;
    return true;
  }
  Answer a;
  a.id = id;
  a.arrived_at = *back;
  a.response = Plan(request, &a.server);
  on_the_way_.push_back(std::move(a));
  return true;
}

std::vector<RequestPool::Answer> SimulatedNetwork::Poll(double now) {
  std::stable_sort(on_the_way_.begin(), on_the_way_.end(),
                   [](const Answer& a, const Answer& b) { return a.arrived_at < b.arrived_at; });
  auto arrived = std::find_if(on_the_way_.begin(), on_the_way_.end(),
                              [now](const Answer& a) { return a.arrived_at > now + 1e-12; });
  std::vector<Answer> out(std::make_move_iterator(on_the_way_.begin()),
                          std::make_move_iterator(arrived));
  on_the_way_.erase(on_the_way_.begin(), arrived);
  return out;
}

std::string DescribeNetwork(const sim::LinkConfig& c) {
  if (c.Ideal()) return "ideal (no delay, no loss)";
  std::string s = absl::StrFormat("%.1f ms one way", 1e3 * c.delay_s);
  if (c.jitter_s > 0.0) {
    absl::StrAppendFormat(&s, " (%s jitter %.1f ms)", sim::JitterName(c.jitter), 1e3 * c.jitter_s);
  }
  if (c.loss > 0.0) absl::StrAppendFormat(&s, ", %.3g %% loss", 100.0 * c.loss);
  if (c.in_order) {
    absl::StrAppendFormat(&s, ", in order (retransmit %.0f ms)", 1e3 * c.retransmit_s);
  }
  return s;
}

}  // namespace mirage::robot_bridge
