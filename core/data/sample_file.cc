#include "core/data/sample_file.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/byte_io.h"
#include "core/data/container_file.h"

namespace mirage::data {
namespace {

constexpr uint32_t kSamplePayloadVersion = 1;

absl::Status WithName(absl::string_view name, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat(name, ": ", s.message()));
}

bool AllFinite(const std::vector<float>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

const char* TechniqueName(Technique t) {
  switch (t) {
    case Technique::kMostConstrained:
      return "most-constrained";
    case Technique::kMinimal:
      return "minimal";
  }
  return "unknown";
}

absl::Status ValidateSampleSet(const SampleSet& set) {
  if (absl::Status s = set.lidar.Validate(); !s.ok()) return s;
  if (set.technique != Technique::kMostConstrained && set.technique != Technique::kMinimal) {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown technique ", static_cast<uint32_t>(set.technique)));
  }
  const size_t n = set.size();
  const size_t beams = static_cast<size_t>(set.lidar.beams);
  if (set.ranges.size() != n * beams || set.goal.size() != 2 * n || set.velocity.size() != 2 * n ||
      set.action.size() != 2 * n || set.flipped.size() != n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "sample arrays disagree: ", n, " samples, ", set.ranges.size(), " ranges (", beams,
        " beams each), ", set.goal.size(), " goal, ", set.velocity.size(), " velocity, ",
        set.action.size(), " action values, ", set.flipped.size(), " flip flags"));
  }
  if (!AllFinite(set.ranges) || !AllFinite(set.goal) || !AllFinite(set.velocity) ||
      !AllFinite(set.action)) {
    return absl::InvalidArgumentError("samples contain non-finite values");
  }
  const auto max_range = static_cast<float>(set.lidar.range_max);
  for (size_t i = 0; i < set.ranges.size(); ++i) {
    if (set.ranges[i] < 0.0f || set.ranges[i] > max_range) {
      return absl::InvalidArgumentError(absl::StrCat("sample ", i / beams, " beam ", i % beams,
                                                     " range ", set.ranges[i], " is outside [0, ",
                                                     max_range, "]"));
    }
  }
  for (uint8_t f : set.flipped) {
    if (f > 1) return absl::InvalidArgumentError("flip flags must be 0 or 1");
  }
  return absl::OkStatus();
}

namespace {

template <typename T>
absl::string_view Bytes(const std::vector<T>& v) {
  return absl::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// The fixed fields before the arrays.
std::string EncodeSampleHead(const SampleSet& set) {
  common::ByteWriter w;
  w.Put<uint32_t>(kSamplePayloadVersion);
  w.Put<uint32_t>(static_cast<uint32_t>(set.technique));
  w.PutString(set.provenance);
  w.Put<int32_t>(set.lidar.beams);
  for (double v :
       {set.lidar.angle_min, set.lidar.angle_increment, set.lidar.range_min, set.lidar.range_max,
        set.lidar.mount.x, set.lidar.mount.y, set.lidar.mount.yaw}) {
    w.Put<double>(v);
  }
  w.Put<uint64_t>(set.size());
  return std::move(w.bytes());
}

// The payload as pieces: 'head' (which must outlive them), then views of the arrays.
std::vector<absl::string_view> SamplePieces(const SampleSet& set, const std::string& head) {
  return {head,
          Bytes(set.ranges),
          Bytes(set.goal),
          Bytes(set.velocity),
          Bytes(set.action),
          Bytes(set.source),
          Bytes(set.flipped)};
}

}  // namespace

std::string EncodeSamplePayload(const SampleSet& set) {
  const std::string head = EncodeSampleHead(set);
  std::string payload;
  for (absl::string_view piece : SamplePieces(set, head))
    payload.append(piece.data(), piece.size());
  return payload;
}

absl::StatusOr<SampleSet> DecodeSamplePayload(absl::string_view name, absl::string_view payload) {
  common::ByteReader r(payload);
  SampleSet set;
  uint32_t version = 0, technique = 0;
  if (absl::Status s = r.Get(&version, "the payload version"); !s.ok()) return WithName(name, s);
  if (version != kSamplePayloadVersion) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": sample payload version ", version, " is not supported"));
  }
  geometry::LidarSpec& l = set.lidar;
  uint64_t count = 0;
  for (absl::Status s :
       {r.Get(&technique, "the technique"), r.GetString(&set.provenance, "the provenance"),
        r.Get(&l.beams, "the beam count"), r.Get(&l.angle_min, "the LiDAR layout"),
        r.Get(&l.angle_increment, "the LiDAR layout"), r.Get(&l.range_min, "the LiDAR layout"),
        r.Get(&l.range_max, "the LiDAR layout"), r.Get(&l.mount.x, "the LiDAR mount"),
        r.Get(&l.mount.y, "the LiDAR mount"), r.Get(&l.mount.yaw, "the LiDAR mount"),
        r.Get(&count, "the sample count")}) {
    if (!s.ok()) return WithName(name, s);
  }
  set.technique = static_cast<Technique>(technique);
  if (absl::Status s = l.Validate(); !s.ok()) {
    return absl::DataLossError(absl::StrCat(name, ": ", s.message()));
  }
  const size_t beams = static_cast<size_t>(l.beams);
  const size_t per_sample = beams * 4 + 6 * 4 + 4 + 1;
  if (r.remaining() % per_sample != 0 || r.remaining() / per_sample != count) {
    return absl::DataLossError(absl::StrCat(name, ": header says ", count, " samples but ",
                                            r.remaining(), " bytes follow (", per_sample,
                                            " per sample)"));
  }
  set.ranges.resize(count * beams);
  set.goal.resize(2 * count);
  set.velocity.resize(2 * count);
  set.action.resize(2 * count);
  set.source.resize(count);
  set.flipped.resize(count);
  for (absl::Status s : {r.GetArray(set.ranges.data(), set.ranges.size(), "the ranges"),
                         r.GetArray(set.goal.data(), set.goal.size(), "the goals"),
                         r.GetArray(set.velocity.data(), set.velocity.size(), "the velocities"),
                         r.GetArray(set.action.data(), set.action.size(), "the actions"),
                         r.GetArray(set.source.data(), set.source.size(), "the sources"),
                         r.GetArray(set.flipped.data(), set.flipped.size(), "the flip flags")}) {
    if (!s.ok()) return WithName(name, s);
  }
  if (absl::Status s = ValidateSampleSet(set); !s.ok()) {
    return absl::DataLossError(absl::StrCat(name, ": ", s.message()));
  }
  return set;
}

absl::Status WriteSampleFile(const std::string& path, const SampleSet& set) {
  if (absl::Status s = ValidateSampleSet(set); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("not writing ", path, ": ", s.message()));
  }
  const std::string head = EncodeSampleHead(set);
  return WriteContainerFile(path, FileKind::kTrainingSamples, SamplePieces(set, head));
}

absl::StatusOr<SampleSet> ReadSampleFile(const std::string& path) {
  std::string payload;
  if (absl::Status s = ReadContainerFile(path, FileKind::kTrainingSamples, &payload); !s.ok()) {
    return s;
  }
  return DecodeSamplePayload(path, payload);
}

}  // namespace mirage::data
