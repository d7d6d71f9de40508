#ifndef MIRAGE_CORE_DATA_SAMPLE_FILE_H_
#define MIRAGE_CORE_DATA_SAMPLE_FILE_H_

#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/data/sample_set.h"

namespace mirage::data {

// Training-sample files ("mirage hallucinate" output): a container of kind kTrainingSamples
// (docs/file_formats.md). Written atomically; InvalidArgument if the set is inconsistent.
absl::Status WriteSampleFile(const std::string& path, const SampleSet& set);

// Reads and checks a sample file: container checks, then array sizes, a valid LiDAR layout,
// finite values, ranges within [0, range_max]. Errors name the file and the problem.
absl::StatusOr<SampleSet> ReadSampleFile(const std::string& path);

// InvalidArgument naming the first inconsistency (array sizes, values) of an in-memory set.
absl::Status ValidateSampleSet(const SampleSet& set);

std::string EncodeSamplePayload(const SampleSet& set);
absl::StatusOr<SampleSet> DecodeSamplePayload(absl::string_view name, absl::string_view payload);

}  // namespace mirage::data

#endif  // MIRAGE_CORE_DATA_SAMPLE_FILE_H_
