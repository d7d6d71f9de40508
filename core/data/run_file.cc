#include "core/data/run_file.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/byte_io.h"
#include "core/data/container_file.h"

namespace mirage::data {
namespace {

constexpr uint32_t kRunPayloadVersion = 1;
constexpr size_t kValuesPerRecord = 8;

absl::Status WithName(absl::string_view name, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat(name, ": ", s.message()));
}

}  // namespace

std::string EncodeRunPayload(const RecordedRun& run) {
  common::ByteWriter w;
  w.Put<uint32_t>(kRunPayloadVersion);
  w.PutString(run.dataset);
  w.Put<uint64_t>(run.seed);
  w.Put<double>(run.rate_hz);
  w.PutString(run.provenance);
  w.Put<uint64_t>(run.records.size());
  for (const RunRecord& r : run.records) {
    const double values[kValuesPerRecord] = {r.t,          r.pose.x,     r.pose.y,    r.pose.yaw,
                                             r.velocity.v, r.velocity.w, r.command.v, r.command.w};
    w.PutArray(values, kValuesPerRecord);
  }
  return std::move(w.bytes());
}

absl::StatusOr<RecordedRun> DecodeRunPayload(absl::string_view name, absl::string_view payload) {
  common::ByteReader r(payload);
  RecordedRun run;
  uint32_t version = 0;
  uint64_t count = 0;
  if (absl::Status s = r.Get(&version, "the payload version"); !s.ok()) return WithName(name, s);
  if (version != kRunPayloadVersion) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": recorded-run payload version ", version, " is not supported"));
  }
  for (absl::Status s :
       {r.GetString(&run.dataset, "the data set name"), r.Get(&run.seed, "the seed"),
        r.Get(&run.rate_hz, "the rate"), r.GetString(&run.provenance, "the provenance"),
        r.Get(&count, "the record count")}) {
    if (!s.ok()) return WithName(name, s);
  }
  if (!(std::isfinite(run.rate_hz) && run.rate_hz > 0.0)) {
    return absl::DataLossError(absl::StrCat(name, ": invalid rate ", run.rate_hz));
  }
  const size_t record_bytes = kValuesPerRecord * sizeof(double);
  if (count != r.remaining() / record_bytes || r.remaining() % record_bytes != 0) {
    return absl::DataLossError(absl::StrCat(name, ": header says ", count, " records but ",
                                            r.remaining(), " bytes follow (", record_bytes,
                                            " per record)"));
  }
  run.records.resize(count);
  double previous_t = -INFINITY;
  for (size_t i = 0; i < count; ++i) {
    double v[kValuesPerRecord];
    if (absl::Status s = r.GetArray(v, kValuesPerRecord, "a record"); !s.ok()) {
      return WithName(name, s);
    }
    for (double x : v) {
      if (!std::isfinite(x)) {
        return absl::DataLossError(absl::StrCat(name, ": record ", i, " has a non-finite value"));
      }
    }
    if (!(v[0] > previous_t)) {
      return absl::DataLossError(
          absl::StrCat(name, ": record ", i, " time ", v[0], " does not increase"));
    }
    previous_t = v[0];
    run.records[i] = {v[0], {v[1], v[2], v[3]}, {v[4], v[5]}, {v[6], v[7]}};
  }
  return run;
}

absl::Status WriteRunFile(const std::string& path, const RecordedRun& run) {
  // Refuse to write what ReadRunFile would refuse to read.
  const std::string payload = EncodeRunPayload(run);
  if (absl::StatusOr<RecordedRun> check = DecodeRunPayload("run", payload); !check.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("not writing ", path, ": ", check.status().message()));
  }
  return WriteContainerFile(path, FileKind::kRecordedRun, payload);
}

absl::StatusOr<RecordedRun> ReadRunFile(const std::string& path) {
  std::string payload;
  if (absl::Status s = ReadContainerFile(path, FileKind::kRecordedRun, &payload); !s.ok()) {
    return s;
  }
  return DecodeRunPayload(path, payload);
}

}  // namespace mirage::data
