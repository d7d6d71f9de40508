#ifndef MIRAGE_TESTS_SUPPORT_BARN_DIR_H_
#define MIRAGE_TESTS_SUPPORT_BARN_DIR_H_

#include <cstdlib>
#include <string>

namespace mirage::testing {

// The BARN folder the tests read (worlds/, containment_walls.txt): $MIRAGE_BARN_DIR when set,
// else the repository's data/barn.
inline std::string BarnDir() {
  if (const char* env = std::getenv("MIRAGE_BARN_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return std::string(MIRAGE_SOURCE_DIR) + "/data/barn";
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_BARN_DIR_H_
