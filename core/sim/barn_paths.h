#ifndef MIRAGE_CORE_SIM_BARN_PATHS_H_
#define MIRAGE_CORE_SIM_BARN_PATHS_H_

#include <string>

#include "absl/status/statusor.h"

namespace mirage::sim {

// Where the BARN data live (data/barn/README.md: worlds/world_NNN.txt, containment_walls.txt,
// summary.csv), and how command lines name a world. One resolver for every binary, script
// default and test.

// The BARN folder: $MIRAGE_BARN_DIR when set; else data/barn under the working directory when
// it has one (a checkout's root); else the data/barn of the source tree this binary was built
// from. Any folder in the same format works.
std::string DefaultBarnDir();

// 'barn_dir'/worlds/world_NNN.txt.
std::string BarnWorldFile(const std::string& barn_dir, int index);

// A world named by its index ("1", "298": the world file of 'barn_dir') or by a path (returned
// as given); empty means world 1. InvalidArgument for an index of more than 9 digits.
absl::StatusOr<std::string> ResolveBarnWorld(const std::string& world,
                                             const std::string& barn_dir = DefaultBarnDir());

// The containment walls of a worlds folder: 'worlds_dir'/../containment_walls.txt.
std::string WallsOfWorldsDir(const std::string& worlds_dir);
// The containment walls beside a world file: its folder's ../containment_walls.txt.
std::string WallsBeside(const std::string& world_path);

}  // namespace mirage::sim

#endif  // MIRAGE_CORE_SIM_BARN_PATHS_H_
