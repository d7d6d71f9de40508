#ifndef MIRAGE_TESTS_SUPPORT_SHARED_DIR_H_
#define MIRAGE_TESTS_SUPPORT_SHARED_DIR_H_

#include <cstdlib>
#include <string>

namespace mirage::testing {

// The project's read-only shared folder (BARN worlds, ...): $MIRAGE_SHARED_DIR, else ../shared
// beside the source tree, as checkouts and CI lay it out.
inline std::string SharedDir() {
  if (const char* env = std::getenv("MIRAGE_SHARED_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return std::string(MIRAGE_SOURCE_DIR) + "/../shared";
}

// The BARN folder of the shared folder.
inline std::string BarnDir() { return SharedDir() + "/barn"; }

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_SHARED_DIR_H_
