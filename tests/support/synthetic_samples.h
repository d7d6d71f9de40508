#ifndef MIRAGE_TESTS_SUPPORT_SYNTHETIC_SAMPLES_H_
#define MIRAGE_TESTS_SUPPORT_SYNTHETIC_SAMPLES_H_

#include <cstdint>

#include "core/data/sample_set.h"

namespace mirage::testing {

// 'n' samples on a small LiDAR of 'beams' beams (clip 2.5 m) whose action is a known smooth
// function of the inputs: v = 0.5 + 0.2 (r_0 - r_last), w = goal_y + 0.3 r_mid. Sources advance
// one record per sample so a block split has many blocks.
data::SampleSet KnownFunctionSamples(int n, int beams, uint64_t seed);

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_SYNTHETIC_SAMPLES_H_
