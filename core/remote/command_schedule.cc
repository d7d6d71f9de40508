#include "core/remote/command_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace mirage::remote {
namespace {
constexpr double kTimeTolerance = 1e-9;  // seconds
}  // namespace

bool CommandSchedule::Accept(uint64_t request, double apply_at, double period_s,
                             const std::vector<robot::Twist>& horizon, double now,
                             std::vector<std::string> states) {
  if (request <= newest_request_ || horizon.empty() || !(period_s > 0.0) ||
      !std::isfinite(apply_at)) {
    return false;
  }
  if (states.size() != horizon.size()) states.clear();
  Segment segment{apply_at, period_s, horizon, std::move(states)};
  if (segment.End() <= now) return false;
  newest_request_ = request;
  // The new horizon replaces everything from its start on; earlier ones end there.
  while (!segments_.empty() && segments_.back().start >= apply_at) segments_.pop_back();
  if (!segments_.empty()) {
    Segment& last = segments_.back();
    const double keep = std::ceil((apply_at - last.start) / last.period);
    last.steps.resize(std::min(last.steps.size(), static_cast<size_t>(std::max(0.0, keep))));
    if (!last.states.empty()) last.states.resize(last.steps.size());
  }
  segments_.push_back(std::move(segment));
  return true;
}

const CommandSchedule::Segment* CommandSchedule::At(double t, size_t* step) const {
  // Times a rounding error apart are the same time: a clock that adds up periods reaches a
  // horizon's start a few ulps early or late.
  t += kTimeTolerance;
  for (size_t i = segments_.size(); i-- > 0;) {
    const Segment& s = segments_[i];
    if (t < s.start) continue;
    if (t >= s.End()) return nullptr;  // later segments start later; this one has ended
    *step = std::min(s.steps.size() - 1, static_cast<size_t>((t - s.start) / s.period));
    return &s;
  }
  return nullptr;
}

std::optional<robot::Twist> CommandSchedule::CommandAt(double t) const {
  size_t step = 0;
  const Segment* s = At(t, &step);
  if (s == nullptr) return std::nullopt;
  return s->steps[step];
}

std::optional<std::string> CommandSchedule::StateAfter(double t) const {
  size_t step = 0;
  const Segment* s = At(t, &step);
  if (s == nullptr || s->states.empty()) return std::nullopt;
  return s->states[step];
}

std::vector<TimedCommand> CommandSchedule::Between(double from, double to) const {
  std::vector<TimedCommand> out;
  double t = from;
  while (t < to) {
    // The next boundary after t: a step's end, a segment's start, or 'to'.
    double next = to;
    robot::Twist cmd;
    size_t step = 0;
    if (const Segment* s = At(t, &step)) {
      cmd = s->steps[step];
      next = std::min(next, s->start + s->period * static_cast<double>(step + 1));
    }
    for (const Segment& s : segments_) {
      if (s.start > t) {
        next = std::min(next, s.start);
        break;
      }
    }
    if (!(next > t)) break;  // no progress (rounding): stop here
    if (!out.empty() && out.back().cmd.v == cmd.v && out.back().cmd.w == cmd.w) {
      out.back().duration_s += next - t;
    } else {
      out.push_back(TimedCommand{cmd, next - t});
    }
    t = next;
  }
  return out;
}

double CommandSchedule::EndsAt() const {
  return segments_.empty() ? -std::numeric_limits<double>::infinity() : segments_.back().End();
}

void CommandSchedule::Clear() { segments_.clear(); }

void CommandSchedule::Forget(double t) {
  size_t keep_from = 0;
  while (keep_from + 1 < segments_.size() && segments_[keep_from + 1].start <= t) ++keep_from;
  if (keep_from > 0) segments_.erase(segments_.begin(), segments_.begin() + keep_from);
  if (!segments_.empty() && segments_.back().End() <= t) segments_.clear();
}

}  // namespace mirage::remote
