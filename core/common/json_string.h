#ifndef MIRAGE_CORE_COMMON_JSON_STRING_H_
#define MIRAGE_CORE_COMMON_JSON_STRING_H_

#include <string>

#include "absl/strings/string_view.h"

namespace mirage::common {

// The contents of a JSON string for 's': quotes and backslashes escaped, \n \r \t as such,
// other control characters as \u00XX; other bytes (UTF-8 included) as they are.
std::string JsonEscape(absl::string_view s);

// 's' as a JSON string, quotes included.
inline std::string JsonString(absl::string_view s) { return "\"" + JsonEscape(s) + "\""; }

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_JSON_STRING_H_
