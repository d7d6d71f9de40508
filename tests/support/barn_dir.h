#ifndef MIRAGE_TESTS_SUPPORT_BARN_DIR_H_
#define MIRAGE_TESTS_SUPPORT_BARN_DIR_H_

#include <string>

#include "core/sim/barn_paths.h"

namespace mirage::testing {

// The BARN folder the tests read: sim::DefaultBarnDir(), the one resolver ($MIRAGE_BARN_DIR when
// set, else the repository's data/barn: tests run in the build tree, which has none).
inline std::string BarnDir() { return sim::DefaultBarnDir(); }

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_BARN_DIR_H_
