// Fuzzes data set file loading: recorded runs (exploration data) and training sample sets, as
// payloads (past the container checksums) and as whole files (container first). The first byte
// picks the path: 0 a run payload, 1 a sample set payload, anything else a whole file of the
// kind its header claims. Properties:
//  - a refusal is DATA_LOSS (truncated, corrupt) or INVALID_ARGUMENT (foreign, inconsistent);
//  - a sample set that loads passes ValidateSampleSet, and its arrays have the sizes its count
//    and layout give;
//  - a run that loads has finite times and poses.
#include <cmath>
#include <cstdint>
#include <string>

#include "absl/strings/string_view.h"
#include "core/data/container_file.h"
#include "core/data/run_file.h"
#include "core/data/sample_file.h"
#include "fuzz/fuzz_check.h"

namespace {

using mirage::data::FileKind;

void CheckRun(const absl::StatusOr<mirage::data::RecordedRun>& run) {
  if (!run.ok()) return CheckFileRefusal(run.status());
  for (const auto& r : run->records) {
    FUZZ_CHECK(std::isfinite(r.t) && std::isfinite(r.pose.x) && std::isfinite(r.pose.y) &&
                   std::isfinite(r.pose.yaw),
               "a loaded run has a non-finite record");
  }
}

void CheckSamples(const absl::StatusOr<mirage::data::SampleSet>& set) {
  if (!set.ok()) return CheckFileRefusal(set.status());
  const absl::Status valid = mirage::data::ValidateSampleSet(*set);
  FUZZ_CHECK(valid.ok(), "a loaded sample set fails validation: %s", valid.ToString().c_str());
  const size_t n = set->size();
  FUZZ_CHECK(set->ranges.size() == n * static_cast<size_t>(set->lidar.beams) &&
                 set->goal.size() == 2 * n && set->action.size() == 2 * n,
             "sizes: %zu samples, %zu ranges", n, set->ranges.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const absl::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0]) {
    case 0:
      CheckRun(mirage::data::DecodeRunPayload("fuzz.run", bytes));
      return 0;
    case 1:
      CheckSamples(mirage::data::DecodeSamplePayload("fuzz.samples", bytes));
      return 0;
    default:
      break;
  }
  absl::StatusOr<FileKind> kind = mirage::data::DetectContainerKind("fuzz.file", bytes);
  if (!kind.ok()) return CheckFileRefusal(kind.status()), 0;
  absl::StatusOr<absl::string_view> payload =
      mirage::data::DecodeContainer("fuzz.file", bytes, *kind);
  if (!payload.ok()) return CheckFileRefusal(payload.status()), 0;
  if (*kind == FileKind::kRecordedRun)
    CheckRun(mirage::data::DecodeRunPayload("fuzz.file", *payload));
  if (*kind == FileKind::kTrainingSamples) {
    CheckSamples(mirage::data::DecodeSamplePayload("fuzz.file", *payload));
  }
  return 0;
}
