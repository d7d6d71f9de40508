#ifndef MIRAGE_CORE_DATA_RUN_FILE_H_
#define MIRAGE_CORE_DATA_RUN_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/data/recorded_run.h"

namespace mirage::data {

// Recorded-run files ("mirage collect" output): a container of kind kRecordedRun whose payload
// is described in docs/file_formats.md. Written atomically; InvalidArgument (and nothing
// written) for a run that could not be read back (non-finite values, times not increasing).
absl::Status WriteRunFile(const std::string& path, const RecordedRun& run);

// Reads and checks a run file: container checks, then the payload's structure, finite values and
// increasing times. Errors name the file and the problem.
absl::StatusOr<RecordedRun> ReadRunFile(const std::string& path);

// The payload encoding alone (exposed for tests and fuzzing).
std::string EncodeRunPayload(const RecordedRun& run);
absl::StatusOr<RecordedRun> DecodeRunPayload(absl::string_view name, absl::string_view payload);

}  // namespace mirage::data

#endif  // MIRAGE_CORE_DATA_RUN_FILE_H_
