#ifndef MIRAGE_CORE_HALLUCINATION_SAMPLE_BUILDER_H_
#define MIRAGE_CORE_HALLUCINATION_SAMPLE_BUILDER_H_

#include <cstdint>
#include <functional>

#include "absl/status/statusor.h"
#include "core/data/recorded_run.h"
#include "core/data/sample_set.h"
#include "core/hallucination/hallucination_config.h"

namespace mirage::hallucination {

// Called now and then with (samples done, samples total) while building.
using ProgressFn = std::function<void(size_t done, size_t total)>;

// Turns a recorded run into training samples with the configured technique, on 'threads'
// threads. Every random draw is seeded from (seed, record index), so the result is identical
// bit for bit for a seed whatever the thread count. InvalidArgument for a bad configuration
// or a run too short for one horizon.
absl::StatusOr<data::SampleSet> BuildSamples(const data::RecordedRun& run,
                                             const HallucinationConfig& config, uint64_t seed,
                                             int threads, const ProgressFn& progress = nullptr);

// Appends the left-right mirror of sample 'i' of 'set' to 'set' (needs a symmetric layout).
void AppendFlipped(data::SampleSet* set, size_t i);

}  // namespace mirage::hallucination

#endif  // MIRAGE_CORE_HALLUCINATION_SAMPLE_BUILDER_H_
