#ifndef MIRAGE_TESTS_SUPPORT_BARN_DIR_H_
#define MIRAGE_TESTS_SUPPORT_BARN_DIR_H_

#include <gtest/gtest.h>

#include <string>

#include "absl/strings/str_format.h"
#include "core/sim/barn_paths.h"
#include "core/sim/barn_world.h"

namespace mirage::testing {

// The BARN folder the tests read: sim::DefaultBarnDir(), the one resolver ($MIRAGE_BARN_DIR when
// set, else the repository's data/barn: tests run in the build tree, which has none).
inline std::string BarnDir() { return sim::DefaultBarnDir(); }

// BARN world 'index' of BarnDir() with its containment walls; a world that does not load fails
// the test (and is an empty world).
inline sim::BarnWorld LoadTestWorld(int index) {
  absl::StatusOr<sim::BarnWorld> w =
      sim::LoadBarnWorld(absl::StrFormat("%s/worlds/world_%03d.txt", BarnDir(), index),
                         BarnDir() + "/containment_walls.txt");
  EXPECT_TRUE(w.ok()) << w.status();
  return w.ok() ? *std::move(w) : sim::BarnWorld{};
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_BARN_DIR_H_
