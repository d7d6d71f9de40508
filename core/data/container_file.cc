#include "core/data/container_file.h"

#include <cstring>

#include "absl/strings/str_cat.h"
#include "core/common/atomic_file.h"
#include "core/common/byte_io.h"
#include "core/common/crc32c.h"

namespace mirage::data {
namespace {

constexpr char kMagic[8] = {'M', 'I', 'R', 'A', 'G', 'E', '\x1a', '\n'};

template <typename T>
T Load(const char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

}  // namespace

absl::string_view FileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::kRecordedRun:
      return "recorded run";
    case FileKind::kTrainingSamples:
      return "training samples";
    case FileKind::kModel:
      return "a model";
  }
  return "unknown kind";
}

// The 32-byte header for a payload made of 'pieces'.
std::string EncodeHeader(FileKind kind, const std::vector<absl::string_view>& pieces) {
  uint64_t size = 0;
  uint32_t crc = 0;
  for (absl::string_view piece : pieces) {
    size += piece.size();
    crc = common::Crc32c(piece.data(), piece.size(), crc);
  }
  common::ByteWriter w;
  w.PutArray(kMagic, sizeof(kMagic));
  w.Put<uint32_t>(kContainerVersion);
  w.Put<uint32_t>(static_cast<uint32_t>(kind));
  w.Put<uint64_t>(size);
  w.Put<uint32_t>(crc);
  w.Put<uint32_t>(common::Crc32c(w.bytes().data(), w.bytes().size()));
  return std::move(w.bytes());
}

std::string EncodeContainer(FileKind kind, absl::string_view payload) {
  std::string file = EncodeHeader(kind, {payload});
  file.append(payload.data(), payload.size());
  return file;
}

absl::StatusOr<FileKind> DetectContainerKind(absl::string_view name, absl::string_view bytes) {
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    if (bytes.size() < sizeof(kMagic) && bytes == absl::string_view(kMagic, bytes.size())) {
      return absl::DataLossError(
          absl::StrCat(name, ": truncated: ", bytes.size(), " bytes, shorter than the header"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": not a Mirage data file (bad magic bytes)"));
  }
  if (bytes.size() < kContainerHeaderSize) {
    return absl::DataLossError(absl::StrCat(name, ": truncated: ", bytes.size(),
                                            " bytes, the header alone is ", kContainerHeaderSize));
  }
  const char* h = bytes.data();
  if (common::Crc32c(h, 28) != Load<uint32_t>(h + 28)) {
    return absl::DataLossError(absl::StrCat(name, ": corrupt header (checksum mismatch)"));
  }
  const auto version = Load<uint32_t>(h + 8);
  if (version != kContainerVersion) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": container version ", version,
                                                   " is not supported (this build reads ",
                                                   kContainerVersion, ")"));
  }
  const auto kind = static_cast<FileKind>(Load<uint32_t>(h + 12));
  if (kind != FileKind::kRecordedRun && kind != FileKind::kTrainingSamples &&
      kind != FileKind::kModel) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": unknown file kind ", static_cast<uint32_t>(kind)));
  }
  return kind;
}

absl::StatusOr<absl::string_view> DecodeContainer(absl::string_view name, absl::string_view bytes,
                                                  FileKind expected) {
  absl::StatusOr<FileKind> kind = DetectContainerKind(name, bytes);
  if (!kind.ok()) return kind.status();
  if (*kind != expected) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": holds ", FileKindName(*kind), ", expected ", FileKindName(expected)));
  }
  const char* h = bytes.data();
  const auto size = Load<uint64_t>(h + 16);
  const size_t have = bytes.size() - kContainerHeaderSize;
  if (size != have) {
    return absl::DataLossError(absl::StrCat(name, size > have ? ": truncated" : ": trailing bytes",
                                            ": header says ", size, " payload bytes, file has ",
                                            have));
  }
  const absl::string_view payload = bytes.substr(kContainerHeaderSize);
  if (common::Crc32c(payload.data(), payload.size()) != Load<uint32_t>(h + 24)) {
    return absl::DataLossError(absl::StrCat(name, ": corrupt payload (checksum mismatch)"));
  }
  return payload;
}

absl::Status WriteContainerFile(const std::string& path, FileKind kind, absl::string_view payload) {
  return WriteContainerFile(path, kind, std::vector<absl::string_view>{payload});
}

absl::Status WriteContainerFile(const std::string& path, FileKind kind,
                                const std::vector<absl::string_view>& payload) {
  const std::string header = EncodeHeader(kind, payload);
  std::vector<absl::string_view> pieces{header};
  pieces.insert(pieces.end(), payload.begin(), payload.end());
  return common::WriteFileAtomically(path, pieces);
}

absl::Status ReadContainerFile(const std::string& path, FileKind expected, std::string* payload) {
  absl::StatusOr<std::string> bytes = common::ReadFile(path);
  if (!bytes.ok()) return bytes.status();
  absl::StatusOr<absl::string_view> body = DecodeContainer(path, *bytes, expected);
  if (!body.ok()) return body.status();
  payload->assign(body->data(), body->size());
  return absl::OkStatus();
}

}  // namespace mirage::data
