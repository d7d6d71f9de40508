#include "core/sim/barn_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/barn_dir.h"

#include <dirent.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "core/common/atomic_file.h"

namespace mirage::sim {
namespace {

using ::testing::HasSubstr;

const std::string kBarn = testing::BarnDir();

std::vector<std::string> WorldFiles() {
  std::vector<std::string> files;
  if (DIR* d = opendir((kBarn + "/worlds").c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.substr(n.size() - 4) == ".txt") files.push_back(kBarn + "/worlds/" + n);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// summary.csv: world index -> (field_cylinders, occupied_cells, optimal_time).
std::map<int, std::vector<double>> Summary() {
  std::map<int, std::vector<double>> rows;
  std::ifstream in(kBarn + "/summary.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    rows[static_cast<int>(v[0])] = {v[1], v[2], v[5]};
  }
  return rows;
}

std::string WorldOne() {
  absl::StatusOr<std::string> text = common::ReadFile(kBarn + "/worlds/world_001.txt");
  EXPECT_TRUE(text.ok()) << text.status();
  return text.ok() ? *text : std::string();
}

TEST(BarnWorldTest, AllShippedWorldsLoadAndMatchTheSummary) {
  const std::vector<std::string> files = WorldFiles();
  ASSERT_EQ(files.size(), 200u);
  const auto summary = Summary();
  for (const std::string& f : files) {
    absl::StatusOr<BarnWorld> w = LoadBarnWorld(f, kBarn + "/containment_walls.txt");
    ASSERT_TRUE(w.ok()) << w.status();
    ASSERT_TRUE(summary.count(w->index)) << f;
    const std::vector<double>& s = summary.at(w->index);
    int occupied = 0;
    for (const std::string& row : w->grid)
      occupied += static_cast<int>(std::count(row.begin(), row.end(), '#'));
    EXPECT_EQ(occupied, static_cast<int>(s[1])) << f;
    // Every occupied cell is a cylinder, plus the 96 containment walls.
    EXPECT_EQ(w->obstacles.size(), static_cast<size_t>(occupied) + 96) << f;
    EXPECT_GE(occupied, static_cast<int>(s[0])) << f;
    EXPECT_NEAR(w->optimal_time_official, s[2], 1e-6) << f;
    EXPECT_NEAR(w->optimal_time_official, w->path_length_official / 2.0, 1e-5) << f;
    EXPECT_EQ(w->rows, 30);
    EXPECT_FALSE(w->path.empty());
    // The start lies in free space, 10 m before the goal.
    for (const auto& o : w->obstacles) {
      ASSERT_GT((o.centre - w->start.Position()).Norm(), 0.3) << f;
    }
    EXPECT_NEAR((w->goal - w->start.Position()).Norm(), 10.0, 1e-9) << f;
  }
}

TEST(BarnWorldTest, WorldOneValuesAndCellCentres) {
  absl::StatusOr<BarnWorld> parsed = ParseBarnWorld(WorldOne(), "world_001", {{1.0, 2.0}});
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  const BarnWorld& w = *parsed;
  EXPECT_EQ(w.index, 1);
  EXPECT_DOUBLE_EQ(w.start.x, -2.25);
  EXPECT_DOUBLE_EQ(w.start.y, 3.0);
  EXPECT_DOUBLE_EQ(w.start.yaw, 1.57);
  EXPECT_DOUBLE_EQ(w.goal.y, 13.0);
  EXPECT_DOUBLE_EQ(w.goal_tolerance, 1.0);
  EXPECT_DOUBLE_EQ(w.time_limit, 100.0);
  EXPECT_NEAR(w.CellCentre(0, 0).x, -4.425, 1e-12);
  EXPECT_NEAR(w.CellCentre(2, 3).x, -4.425 + 0.30, 1e-12);
  EXPECT_NEAR(w.CellCentre(2, 3).y, 5.175 + 0.45, 1e-12);
  EXPECT_TRUE(w.Occupied(0, 0));  // row 0 is a solid wall
  EXPECT_EQ(w.path.size(), 37u);
  EXPECT_EQ(w.path.front(), std::make_pair(26, 0));
  EXPECT_DOUBLE_EQ(w.obstacles.back().centre.x, 1.0);  // the walls come last
  EXPECT_DOUBLE_EQ(w.obstacles.back().radius, 0.075);
}

TEST(BarnWorldTest, TruncatedOrDamagedFilesAreRefusedNamingTheLine) {
  const std::string text = WorldOne();
  ASSERT_FALSE(text.empty());
  // Cut anywhere: always an error (most often the missing 'end').
  for (size_t n = 0; n + 5 < text.size(); n += 97) {
    EXPECT_FALSE(ParseBarnWorld(text.substr(0, n), "cut", {}).ok()) << "cut at " << n;
  }
  auto error = [](const std::string& t) {
    return std::string(ParseBarnWorld(t, "w.txt", {}).status().message());
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_THAT(error(replace("resolution 0.15", "resolution abc")), HasSubstr("w.txt:5:"));
  EXPECT_THAT(error(replace("goal_xy -2.250 13.000", "goal_xy -2.250 nan")),
              HasSubstr("not a finite number"));
  EXPECT_THAT(error(replace("obstacle_radius 0.075", "obstacle_raduis 0.075")),
              HasSubstr("unknown key 'obstacle_raduis'"));
  EXPECT_THAT(error(replace("..#....", "..X....")), HasSubstr("characters of '#' and '.'"));
  EXPECT_THAT(error(replace("26,0 26,0", "26,0 99,0")), HasSubstr("not a cell of the grid"));
  EXPECT_THAT(error(replace("start_xyyaw -2.250 3.000 1.5700\n", "")), HasSubstr("missing"));
  EXPECT_THAT(error(replace("path 37", "path 38")), HasSubstr("header says 38"));
}

TEST(BarnWorldTest, ContainmentWallsParse) {
  const auto walls = *ParseContainmentWalls("# comment\n-4.425 0.075\n-4.425 0.225\n", "walls");
  ASSERT_EQ(walls.size(), 2u);
  EXPECT_DOUBLE_EQ(walls[1].y, 0.225);
  EXPECT_THAT(std::string(ParseContainmentWalls("1 2 3\n", "walls").status().message()),
              HasSubstr("walls:1:"));
  EXPECT_FALSE(ParseContainmentWalls("1 inf\n", "walls").ok());
  EXPECT_EQ(LoadBarnWorld(kBarn + "/worlds/world_001.txt", "/nonexistent").status().code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace mirage::sim
