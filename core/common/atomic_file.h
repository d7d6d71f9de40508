#ifndef MIRAGE_CORE_COMMON_ATOMIC_FILE_H_
#define MIRAGE_CORE_COMMON_ATOMIC_FILE_H_

#include <string>
#include <vector>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace mirage::common {

// Writes 'contents' to 'path' atomically: a temporary file in the same directory is written,
// fsync'ed and renamed over 'path'. A crash at any point leaves either the old file or the
// new one, never a partial file; on failure the temporary file is removed.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view contents);
// The same for contents given as consecutive pieces (written without joining them first).
absl::Status WriteFileAtomically(const std::string& path,
                                 const std::vector<absl::string_view>& pieces);

// Reads the whole file. Errors name the path: NotFound, PermissionDenied, InvalidArgument for
// something that is not a regular file, Internal otherwise.
absl::StatusOr<std::string> ReadFile(const std::string& path);

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_ATOMIC_FILE_H_
