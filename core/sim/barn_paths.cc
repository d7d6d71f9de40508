#include "core/sim/barn_paths.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/quote.h"

namespace mirage::sim {

std::string DefaultBarnDir() {
  if (const char* env = std::getenv("MIRAGE_BARN_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  std::error_code ec;
  if (std::filesystem::is_directory("data/barn/worlds", ec)) return "data/barn";
  return MIRAGE_DEFAULT_BARN_DIR;
}

std::string BarnWorldFile(const std::string& barn_dir, int index) {
  return absl::StrFormat("%s/worlds/world_%03d.txt", barn_dir, index);
}

absl::StatusOr<std::string> ResolveBarnWorld(const std::string& world,
                                             const std::string& barn_dir) {
  if (world.empty()) return BarnWorldFile(barn_dir, 1);
  if (world.find_first_not_of("0123456789") != std::string::npos) return world;
  int index = 0;
  if (world.size() > 9 || !absl::SimpleAtoi(world, &index)) {
    return absl::InvalidArgumentError(
        absl::StrCat("world ", common::QuoteForMessage(world), ": an index has at most 9 digits"));
  }
  return BarnWorldFile(barn_dir, index);
}

std::string WallsOfWorldsDir(const std::string& worlds_dir) {
  return (std::filesystem::path(worlds_dir) / ".." / "containment_walls.txt").string();
}

std::string WallsBeside(const std::string& world_path) {
  return WallsOfWorldsDir(std::filesystem::path(world_path).parent_path().string());
}

}  // namespace mirage::sim
