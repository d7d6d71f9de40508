#ifndef MIRAGE_CORE_COMMON_STATUS_CODES_H_
#define MIRAGE_CORE_COMMON_STATUS_CODES_H_

#include "absl/strings/string_view.h"

namespace mirage::common {

// The 17 canonical status codes, 0 (OK) to 16 (UNAUTHENTICATED); absl's and gRPC's agree.
inline constexpr int kStatusCodeCount = 17;

// 'code' itself when it is one of the 17, else 2 (UNKNOWN), as gRPC maps unknown codes.
inline int NormalisedStatusCode(int code) {
  return code >= 0 && code < kStatusCodeCount ? code : 2;
}

// A code's canonical name, as absl::StatusCodeToString gives it ("INVALID_ARGUMENT");
// "UNKNOWN" for a value that is no code.
absl::string_view StatusCodeName(int code);

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_STATUS_CODES_H_
