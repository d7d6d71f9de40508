#include "core/sim/barn_world.h"

#include <cmath>
#include <set>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/common/atomic_file.h"

namespace mirage::sim {
namespace {

// Keys that carry only information for people (difficulty metrics, provenance, trial times).
const std::set<std::string>& InformationalKeys() {
  static const auto* keys = new std::set<std::string>{"source",
                                                      "axes",
                                                      "path_length_cellcentres",
                                                      "metrics_published",
                                                      "norm_metrics_published",
                                                      "trial_times_2020",
                                                      "field_cylinders",
                                                      "enclosed_cells_filled",
                                                      "enclosed_cells_left_free",
                                                      "occupied_cells"};
  return *keys;
}

// Splits a file into lines (without '\r'), keeping line numbers 1-based by position.
std::vector<std::string> Lines(absl::string_view text) {
  std::vector<std::string> lines = absl::StrSplit(text, '\n');
  for (std::string& l : lines) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
  }
  return lines;
}

class Parser {
 public:
  Parser(absl::string_view name, std::vector<std::string> lines)
      : name_(name), lines_(std::move(lines)) {}

  absl::Status Error(size_t line, absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(name_, ":", line + 1, ": ", what));
  }

  // The numbers after the key on 'line', exactly 'count' of them, finite.
  absl::Status Numbers(size_t line, const std::vector<std::string>& words, size_t count,
                       double* out) const {
    if (words.size() != count + 1) {
      return Error(line, absl::StrCat("'", words[0], "' needs ", count, " number(s)"));
    }
    for (size_t i = 0; i < count; ++i) {
      if (!absl::SimpleAtod(words[i + 1], &out[i]) || !std::isfinite(out[i])) {
        return Error(line, absl::StrCat("'", words[i + 1], "' is not a finite number"));
      }
    }
    return absl::OkStatus();
  }

  // The world: every line's key, then the required keys' check, then the obstacles (one disc
  // per occupied cell, and the containment walls).
  absl::StatusOr<BarnWorld> Parse(const std::vector<geometry::Vec2>& walls) {
    BarnWorld w;
    std::set<std::string> seen;
    bool ended = false;
    for (size_t i = 0; i < lines_.size() && !ended; ++i) {
      const std::vector<std::string> words = absl::StrSplit(lines_[i], ' ', absl::SkipEmpty());
      if (words.empty()) continue;
      seen.insert(words[0]);
      if (absl::Status s = ParseKey(words, &i, &w, &ended); !s.ok()) return s;
    }
    if (!ended) return Error(lines_.size(), "no 'end' line (truncated file?)");
    for (const char* required :
         {"rows", "cols", "resolution", "cell00_centre_xy", "obstacle_radius", "start_xyyaw",
          "goal_xy", "goal_tolerance", "time_limit", "optimal_time_official", "grid"}) {
      if (!seen.count(required)) {
        return absl::InvalidArgumentError(absl::StrCat(name_, ": missing '", required, "'"));
      }
    }
    for (int r = 0; r < w.rows; ++r) {
      for (int c = 0; c < w.cols; ++c) {
        if (w.Occupied(r, c)) w.obstacles.push_back({w.CellCentre(r, c), w.obstacle_radius});
      }
    }
    for (const geometry::Vec2& p : walls) w.obstacles.push_back({p, w.obstacle_radius});
    return w;
  }

 private:
  // One keyed line (line *i, split into 'words'); a grid or path key also reads the lines after
  // it and moves *i past them. Sets *ended at 'end'.
  absl::Status ParseKey(const std::vector<std::string>& words, size_t* i, BarnWorld* w,
                        bool* ended) const {
    const std::string& key = words[0];
    double v[3];
    if (key == "world" || key == "rows" || key == "cols") {
      if (absl::Status n = Numbers(*i, words, 1, v); !n.ok()) return n;
      if (v[0] != std::floor(v[0]) || v[0] < 0 || v[0] > 1000) {
        return Error(*i, absl::StrCat("'", key, "' must be an integer in [0, 1000]"));
      }
      (key == "world" ? w->index : key == "rows" ? w->rows : w->cols) = static_cast<int>(v[0]);
    } else if (key == "resolution" || key == "obstacle_radius" || key == "goal_tolerance" ||
               key == "time_limit" || key == "path_length_official" ||
               key == "optimal_time_official") {
      if (absl::Status n = Numbers(*i, words, 1, v); !n.ok()) return n;
      if (v[0] <= 0) return Error(*i, absl::StrCat("'", key, "' must be positive"));
      (key == "resolution"             ? w->resolution
       : key == "obstacle_radius"      ? w->obstacle_radius
       : key == "goal_tolerance"       ? w->goal_tolerance
       : key == "time_limit"           ? w->time_limit
       : key == "path_length_official" ? w->path_length_official
                                       : w->optimal_time_official) = v[0];
    } else if (key == "cell00_centre_xy" || key == "goal_xy") {
      if (absl::Status n = Numbers(*i, words, 2, v); !n.ok()) return n;
      (key == "goal_xy" ? w->goal : w->cell00) = {v[0], v[1]};
    } else if (key == "start_xyyaw") {
      if (absl::Status n = Numbers(*i, words, 3, v); !n.ok()) return n;
      w->start = {v[0], v[1], v[2]};
    } else if (key == "grid" || key == "cspace") {
      return ParseGrid(key, i, w);
    } else if (key == "path") {
      return ParsePath(words, i, w);
    } else if (key == "end") {
      *ended = true;
    } else if (!InformationalKeys().count(key)) {
      return Error(*i, absl::StrCat("unknown key '", key, "'"));
    }
    return absl::OkStatus();
  }

  // The rows x cols characters after a 'grid' (kept) or 'cspace' (checked only) line.
  absl::Status ParseGrid(const std::string& key, size_t* i, BarnWorld* w) const {
    if (w->rows < 1 || w->cols < 1) return Error(*i, "'rows' and 'cols' must come before the grid");
    for (int r = 0; r < w->rows; ++r) {
      const size_t at = *i + 1 + r;
      if (at >= lines_.size()) return Error(at, "the file ends inside the grid (truncated)");
      const std::string& row = lines_[at];
      if (static_cast<int>(row.size()) != w->cols ||
          row.find_first_not_of("#.") != std::string::npos) {
        return Error(
            at, absl::StrCat("grid row ", r, " must be ", w->cols, " characters of '#' and '.'"));
      }
      if (key == "grid") w->grid.push_back(row);
    }
    *i += w->rows;
    return absl::OkStatus();
  }

  // A 'path N' line and the line of N "row,col" cells after it.
  absl::Status ParsePath(const std::vector<std::string>& words, size_t* i, BarnWorld* w) const {
    double v[1];
    if (absl::Status n = Numbers(*i, words, 1, v); !n.ok()) return n;
    if (*i + 1 >= lines_.size()) return Error(*i + 1, "the file ends before the path (truncated)");
    const std::vector<std::string> cells = absl::StrSplit(lines_[*i + 1], ' ', absl::SkipEmpty());
    if (static_cast<double>(cells.size()) != v[0]) {
      return Error(*i + 1, absl::StrCat("path has ", cells.size(), " cells, header says ", v[0]));
    }
    for (const std::string& cell : cells) {
      const std::pair<std::string, std::string> rc = absl::StrSplit(cell, ',');
      int r, c;
      if (!absl::SimpleAtoi(rc.first, &r) || !absl::SimpleAtoi(rc.second, &c) || r < 0 || c < 0 ||
          r >= w->rows || c >= w->cols) {
        return Error(*i + 1, absl::StrCat("path cell '", cell, "' is not a cell of the grid"));
      }
      w->path.emplace_back(r, c);
    }
    ++*i;
    return absl::OkStatus();
  }

  std::string name_;
  std::vector<std::string> lines_;
};

}  // namespace

absl::StatusOr<std::vector<geometry::Vec2>> ParseContainmentWalls(absl::string_view text,
                                                                  absl::string_view name) {
  std::vector<geometry::Vec2> walls;
  const std::vector<std::string> lines = Lines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty() || lines[i][0] == '#') continue;
    const std::vector<std::string> words = absl::StrSplit(lines[i], ' ', absl::SkipEmpty());
    double x, y;
    if (words.size() != 2 || !absl::SimpleAtod(words[0], &x) || !absl::SimpleAtod(words[1], &y) ||
        !std::isfinite(x) || !std::isfinite(y)) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ":", i + 1, ": expected 'x y' (two finite numbers)"));
    }
    walls.push_back({x, y});
  }
  return walls;
}

absl::StatusOr<BarnWorld> ParseBarnWorld(absl::string_view text, absl::string_view name,
                                         const std::vector<geometry::Vec2>& walls) {
  return Parser(name, Lines(text)).Parse(walls);
}

absl::StatusOr<BarnWorld> LoadBarnWorld(const std::string& world_path,
                                        const std::string& walls_path) {
  absl::StatusOr<std::string> walls_text = common::ReadFile(walls_path);
  if (!walls_text.ok()) return walls_text.status();
  absl::StatusOr<std::vector<geometry::Vec2>> walls =
      ParseContainmentWalls(*walls_text, walls_path);
  if (!walls.ok()) return walls.status();
  absl::StatusOr<std::string> text = common::ReadFile(world_path);
  if (!text.ok()) return text.status();
  return ParseBarnWorld(*text, world_path, *walls);
}

}  // namespace mirage::sim
