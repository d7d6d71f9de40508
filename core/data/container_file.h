#ifndef MIRAGE_CORE_DATA_CONTAINER_FILE_H_
#define MIRAGE_CORE_DATA_CONTAINER_FILE_H_

#include <cstdint>
#include <string>
#include <vector>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace mirage::data {

// What a Mirage data file holds; stored in its header.
enum class FileKind : uint32_t {
  kRecordedRun = 1,
  kTrainingSamples = 2,
  kModel = 3,  // a trained network (payload: mirage.model.v1.Model)
};

absl::string_view FileKindName(FileKind kind);

// The container every Mirage data file uses (docs/file_formats.md), little-endian:
//   0  8  magic "MIRAGE\x1a\n"
//   8  4  container version (1)
//  12  4  kind (FileKind)
//  16  8  payload size in bytes
//  24  4  CRC-32C of the payload
//  28  4  CRC-32C of bytes 0..27
//  32     payload
inline constexpr size_t kContainerHeaderSize = 32;
inline constexpr uint32_t kContainerVersion = 1;

// Header + payload, ready to be written.
std::string EncodeContainer(FileKind kind, absl::string_view payload);

// Checks the header (magic, version, kind, sizes, both checksums) and returns the payload.
// Every error is DataLoss (truncated, corrupt) or InvalidArgument (foreign or wrong kind) and
// its message starts with 'name' (the file's path).
absl::StatusOr<absl::string_view> DecodeContainer(absl::string_view name, absl::string_view bytes,
                                                  FileKind expected);

// The kind a file claims in its header (magic, header checksum and version checked; the
// payload is not). For tools that accept any Mirage data file.
absl::StatusOr<FileKind> DetectContainerKind(absl::string_view name, absl::string_view bytes);

// Encodes and writes atomically (temp file + rename).
absl::Status WriteContainerFile(const std::string& path, FileKind kind, absl::string_view payload);
// The same for a payload given as consecutive pieces, written without joining them.
absl::Status WriteContainerFile(const std::string& path, FileKind kind,
                                const std::vector<absl::string_view>& payload);

// Reads the whole file and checks it; on success '*payload' is the checked payload.
absl::Status ReadContainerFile(const std::string& path, FileKind expected, std::string* payload);

}  // namespace mirage::data

#endif  // MIRAGE_CORE_DATA_CONTAINER_FILE_H_
