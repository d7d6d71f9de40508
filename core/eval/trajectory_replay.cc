#include "core/eval/trajectory_replay.h"

#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/common/atomic_file.h"

namespace mirage::eval {
namespace {

constexpr absl::string_view kHeader = "t,x,y,yaw";
constexpr const char* kFieldNames[4] = {"t", "x", "y", "yaw"};
// WriteTrajectoryCsv prints t to 0.1 ms: a run that stopped on the limit may read this short.
constexpr double kTimeResolution = 1e-3;

absl::Status LineError(absl::string_view name, size_t line, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(name, ":", line, ": ", what));
}

// Decimal notation only: digits, sign, point and exponent (no spaces, "inf", "nan" or hex).
bool PlainNumber(absl::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) {
      return false;
    }
  }
  return true;
}

}  // namespace

absl::StatusOr<std::vector<sim::TrajectoryPoint>> ParseTrajectoryCsv(absl::string_view text,
                                                                     absl::string_view name) {
  std::vector<absl::string_view> lines = absl::StrSplit(text, '\n');
  if (!lines.empty() && lines.back().empty()) lines.pop_back();  // the final newline
  for (absl::string_view& l : lines) {
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
  }
  if (lines.empty()) return absl::InvalidArgumentError(absl::StrCat(name, ": empty trajectory"));
  if (lines[0] != kHeader) {
    return LineError(name, 1, absl::StrCat("expected the header '", kHeader, "'"));
  }
  if (lines.size() < 2) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": no trajectory rows"));
  }
  std::vector<sim::TrajectoryPoint> points;
  points.reserve(lines.size() - 1);
  for (size_t i = 1; i < lines.size(); ++i) {
    const size_t line = i + 1;
    const std::vector<absl::string_view> fields = absl::StrSplit(lines[i], ',');
    if (fields.size() != 4) {
      return LineError(name, line,
                       absl::StrCat("expected 4 fields (t,x,y,yaw), got ",
                                    lines[i].empty() ? 0 : fields.size()));
    }
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!PlainNumber(fields[k]) || !absl::SimpleAtod(fields[k], &v[k]) || !std::isfinite(v[k])) {
        return LineError(name, line,
                         absl::StrCat(kFieldNames[k], " '", fields[k], "' is not a finite number"));
      }
    }
    if (v[0] < 0.0) return LineError(name, line, "t must not be negative");
    if (!points.empty() && !(v[0] > points.back().t)) {
      return LineError(name, line, absl::StrCat("t ", fields[0], " does not increase"));
    }
    points.push_back({v[0], v[1], v[2], v[3]});
  }
  return points;
}

absl::StatusOr<std::vector<sim::TrajectoryPoint>> ReadTrajectoryCsv(const std::string& path) {
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseTrajectoryCsv(*text, path);
}

ReplayResult ReplayTrajectory(const sim::BarnWorld& world,
                              const std::vector<sim::TrajectoryPoint>& trajectory,
                              const ReplayConfig& config) {
  ReplayResult r;
  if (trajectory.empty()) {
    r.incomplete = true;
    return r;
  }
  double timer_start = -1.0;  // not started
  auto timer = [&](double t) { return timer_start < 0.0 ? 0.0 : t - timer_start; };
  auto limit_clock = [&](double t) { return timer_start < 0.0 ? t : t - timer_start; };
  for (size_t k = 0; k < trajectory.size(); ++k) {
    const sim::TrajectoryPoint& p = trajectory[k];
    const geometry::Vec2 position{p.x, p.y};
    if (timer_start < 0.0 &&
        (position - world.start.Position()).Norm() >= config.timer_start_distance) {
      timer_start = p.t;
    }
    const bool contact =
        sim::Collides(config.collision_outline, {p.x, p.y, p.yaw}, world.obstacles);
    const bool arrived = (position - world.goal).Norm() <= world.goal_tolerance;
    if (!contact && !arrived) continue;
    r.end_row = k;
    r.rows_after_end = trajectory.size() - 1 - k;
    r.time = timer(p.t);
    if (limit_clock(p.t) >= world.time_limit) {
      r.timeout = true;
    } else if (contact) {
      r.collision = true;
    } else {
      r.success = true;
      r.score = sim::BarnScore(true, r.time, world.optimal_time_official, 2.0);
      r.score_4_8 = sim::BarnScore(true, r.time, world.optimal_time_official, 4.0);
    }
    return r;
  }
  const double last = trajectory.back().t;
  r.end_row = trajectory.size() - 1;
  r.time = timer(last);
  if (limit_clock(last) >= world.time_limit - kTimeResolution) {
    r.timeout = true;
  } else {
    r.incomplete = true;
  }
  return r;
}

}  // namespace mirage::eval
