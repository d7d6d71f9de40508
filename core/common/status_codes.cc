#include "core/common/status_codes.h"

#include <array>
#include <string>

#include "absl/status/status.h"

namespace mirage::common {

absl::string_view StatusCodeName(int code) {
  static const std::array<std::string, kStatusCodeCount> names = [] {
    std::array<std::string, kStatusCodeCount> n;
    for (int c = 0; c < kStatusCodeCount; ++c) {
      n[c] = absl::StatusCodeToString(static_cast<absl::StatusCode>(c));
    }
    return n;
  }();
  return names[static_cast<size_t>(NormalisedStatusCode(code))];
}

}  // namespace mirage::common
