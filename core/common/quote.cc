#include "core/common/quote.h"

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"

namespace mirage::common {

std::string QuoteForMessage(absl::string_view value, size_t max_bytes) {
  const absl::string_view shown = value.substr(0, max_bytes);
  std::string out = absl::StrCat("'", absl::CHexEscape(shown), "'");
  if (shown.size() < value.size()) {
    absl::StrAppend(&out, "... (+", value.size() - shown.size(), " bytes)");
  }
  return out;
}

}  // namespace mirage::common
