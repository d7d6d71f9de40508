#ifndef MIRAGE_CORE_COMMON_ATOMIC_FILE_H_
#define MIRAGE_CORE_COMMON_ATOMIC_FILE_H_

#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace mirage::common {

// Writes 'contents' to 'path' atomically: a temporary file in the same directory is written,
// fsync'ed and renamed over 'path'. A crash at any point leaves either the old file or the
// new one, never a partial file; on failure the temporary file is removed.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view contents);

// Reads the whole file; NotFound / PermissionDenied / DataLoss name the path.
absl::StatusOr<std::string> ReadFile(const std::string& path);

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_ATOMIC_FILE_H_
