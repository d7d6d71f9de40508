#include "robot_bridge/ros2/ros2_names.h"

#include <cctype>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/common/quote.h"

namespace mirage::robot_bridge::ros2 {
namespace {

constexpr uint32_t kMaxDomainId = 232;

bool ValidToken(absl::string_view token) {
  if (token.empty()) return false;
  const unsigned char first = static_cast<unsigned char>(token.front());
  if (!(std::isalpha(first) || first == '_')) return false;
  for (char c : token) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || u == '_')) return false;
  }
  return true;
}

// 'path' as tokens between single slashes (no leading, trailing or double slash).
absl::Status CheckTokens(absl::string_view path, absl::string_view what) {
  for (absl::string_view token : absl::StrSplit(path, '/')) {
    if (!ValidToken(token)) {
      return absl::InvalidArgumentError(absl::StrCat(
          what, " ", common::QuoteForMessage(path),
          " is not a ROS 2 name (tokens of letters, digits and '_' between single slashes, "
          "not starting with a digit)"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::string> FullyQualifiedName(absl::string_view name, absl::string_view ns) {
  if (ns.empty() || ns.front() != '/') {
    return absl::InvalidArgumentError(
        absl::StrCat("namespace ", common::QuoteForMessage(ns), " must start with '/'"));
  }
  if (ns != "/") {
    if (absl::Status st = CheckTokens(ns.substr(1), "namespace"); !st.ok()) return st;
  }
  if (name.empty()) return absl::InvalidArgumentError("a topic name is empty");
  if (name.front() == '/') {
    if (absl::Status st = CheckTokens(name.substr(1), "topic"); !st.ok()) return st;
    return std::string(name);
  }
  if (absl::Status st = CheckTokens(name, "topic"); !st.ok()) return st;
  return ns == "/" ? absl::StrCat("/", name) : absl::StrCat(ns, "/", name);
}

absl::StatusOr<std::string> DdsTopicName(absl::string_view name, absl::string_view ns) {
  absl::StatusOr<std::string> fq = FullyQualifiedName(name, ns);
  if (!fq.ok()) return fq.status();
  return absl::StrCat("rt", *fq);
}

absl::StatusOr<uint32_t> DomainId(int configured, const char* env) {
  if (configured >= 0) {
    if (static_cast<uint32_t>(configured) > kMaxDomainId) {
      return absl::InvalidArgumentError(
          absl::StrCat("domain_id ", configured, " is outside ROS 2's 0-", kMaxDomainId));
    }
    return static_cast<uint32_t>(configured);
  }
  if (env == nullptr || *env == '\0') return 0u;
  uint32_t id = 0;
  if (!absl::SimpleAtoi(env, &id) || id > kMaxDomainId) {
    return absl::InvalidArgumentError(absl::StrCat("ROS_DOMAIN_ID=", common::QuoteForMessage(env),
                                                   " is not a domain id (0-", kMaxDomainId, ")"));
  }
  return id;
}

}  // namespace mirage::robot_bridge::ros2
