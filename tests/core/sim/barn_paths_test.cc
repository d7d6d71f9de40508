// The one BARN path resolver: the default folder (environment, working directory, the
// repository's data/barn), worlds by number or path, and the walls beside them.
#include "core/sim/barn_paths.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

#include "core/sim/barn_world.h"

namespace mirage::sim {
namespace {

class BarnPathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* env = std::getenv("MIRAGE_BARN_DIR")) saved_ = env;
    unsetenv("MIRAGE_BARN_DIR");
  }
  void TearDown() override {
    if (saved_.empty()) {
      unsetenv("MIRAGE_BARN_DIR");
    } else {
      setenv("MIRAGE_BARN_DIR", saved_.c_str(), 1);
    }
  }
  std::string saved_;
};

TEST_F(BarnPathsTest, TheDefaultIsTheRepositorysDataUnlessTheEnvironmentSaysOtherwise) {
  // The tests run in the build tree, which has no data/barn: the source tree's is the default.
  const std::string repo = std::string(MIRAGE_SOURCE_DIR) + "/data/barn";
  ASSERT_FALSE(std::filesystem::exists("data/barn/worlds"));
  EXPECT_EQ(std::filesystem::canonical(DefaultBarnDir()), std::filesystem::canonical(repo));
  setenv("MIRAGE_BARN_DIR", "/somewhere/else", 1);
  EXPECT_EQ(DefaultBarnDir(), "/somewhere/else");
  setenv("MIRAGE_BARN_DIR", "", 1);  // empty: not set
  EXPECT_EQ(std::filesystem::canonical(DefaultBarnDir()), std::filesystem::canonical(repo));
}

TEST_F(BarnPathsTest, TheShippedDataLoad) {
  // Every world the repository carries loads with the walls beside it: 200 of indices 0-299.
  int worlds = 0;
  for (int index = 0; index < 300; ++index) {
    const std::string file = BarnWorldFile(DefaultBarnDir(), index);
    if (!std::filesystem::exists(file)) continue;
    ++worlds;
    absl::StatusOr<BarnWorld> world = LoadBarnWorld(file, WallsBeside(file));
    ASSERT_TRUE(world.ok()) << world.status();
    EXPECT_EQ(world->index, index);
  }
  EXPECT_EQ(worlds, 200);
}

TEST_F(BarnPathsTest, WorldsByNumberOrPath) {
  EXPECT_EQ(*ResolveBarnWorld("1", "/d"), "/d/worlds/world_001.txt");
  EXPECT_EQ(*ResolveBarnWorld("298", "/d"), "/d/worlds/world_298.txt");
  EXPECT_EQ(*ResolveBarnWorld("", "/d"), "/d/worlds/world_001.txt");
  EXPECT_EQ(*ResolveBarnWorld("9999", "/d"), "/d/worlds/world_9999.txt");
  EXPECT_EQ(*ResolveBarnWorld("my/world.txt", "/d"), "my/world.txt");
  EXPECT_EQ(*ResolveBarnWorld("12a", "/d"), "12a");  // not a number: a path
  const absl::StatusOr<std::string> huge = ResolveBarnWorld(std::string(400, '7'), "/d");
  ASSERT_EQ(huge.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_LT(huge.status().message().size(), 200u);  // the value is quoted truncated
  EXPECT_EQ(WallsBeside("/d/worlds/world_001.txt"), "/d/worlds/../containment_walls.txt");
  EXPECT_EQ(WallsOfWorldsDir("/d/worlds"), "/d/worlds/../containment_walls.txt");
}

}  // namespace
}  // namespace mirage::sim
