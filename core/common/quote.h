#ifndef MIRAGE_CORE_COMMON_QUOTE_H_
#define MIRAGE_CORE_COMMON_QUOTE_H_

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace mirage::common {

// How many bytes of a value from outside a message quotes (QuoteForMessage's default).
inline constexpr size_t kQuotedBytes = 64;

// A value that came from outside (a client's policy name, say) as an error message may quote
// it: in single quotes, at most 'max_bytes' bytes of it, control and non-ASCII bytes escaped
// (C-style, so the message is printable ASCII), and a cut value followed by how much was cut:
// 'aaaa'... (+59936 bytes). A message then has a bounded size whatever the client sent - a
// 70 kB name echoed whole made a status trailer that HTTP/2 peers refuse.
std::string QuoteForMessage(absl::string_view value, size_t max_bytes = kQuotedBytes);

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_QUOTE_H_
