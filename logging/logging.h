#ifndef MIRAGE_LOGGING_LOGGING_H_
#define MIRAGE_LOGGING_LOGGING_H_

#include <cstdint>
#include <initializer_list>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

// Structured logging for the server and the bridge (spdlog, to stderr; stdout stays for the
// one "listening on" line that scripts read). An event is a message and key=value fields:
//   text: 2026-12-15T08:00:00.123Z info  reloaded models generation=2 policies=7
//   json: {"ts":"2026-12-15T08:00:00.123Z","level":"info","msg":"reloaded models",
//          "generation":2,"policies":7}
namespace mirage::logging {

enum class Format { kText, kJson };

// One key=value of an event. Numbers and booleans stay unquoted in JSON.
class Field {
 public:
  Field(absl::string_view key, absl::string_view value);
  Field(absl::string_view key, const char* value) : Field(key, absl::string_view(value)) {}
  Field(absl::string_view key, const std::string& value) : Field(key, absl::string_view(value)) {}
  Field(absl::string_view key, int64_t value);
  Field(absl::string_view key, int value) : Field(key, static_cast<int64_t>(value)) {}
  Field(absl::string_view key, uint64_t value);
  Field(absl::string_view key, double value);
  Field(absl::string_view key, bool value);

  absl::string_view key() const { return key_; }
  const std::string& value() const { return value_; }
  bool quoted() const { return quoted_; }

 private:
  absl::string_view key_;
  std::string value_;
  bool quoted_ = true;
};

enum class Level { kTrace, kDebug, kInfo, kWarn, kError, kOff };

// True for trace, debug, info, warn, error and off: the levels Setup takes.
bool IsLevelName(absl::string_view level);

// Sets up the process's logger: 'level' is trace, debug, info, warn, error or off.
// InvalidArgument for another level; the logger is unchanged then.
absl::Status Setup(absl::string_view level, Format format);

// True if events at 'level' are written (to skip building fields that would be dropped).
bool Enabled(Level level);

void Log(Level level, absl::string_view message, std::initializer_list<Field> fields = {});
inline void Debug(absl::string_view m, std::initializer_list<Field> f = {}) {
  Log(Level::kDebug, m, f);
}
inline void Info(absl::string_view m, std::initializer_list<Field> f = {}) {
  Log(Level::kInfo, m, f);
}
inline void Warn(absl::string_view m, std::initializer_list<Field> f = {}) {
  Log(Level::kWarn, m, f);
}
inline void Error(absl::string_view m, std::initializer_list<Field> f = {}) {
  Log(Level::kError, m, f);
}

// The event line's payload (after timestamp and level), as Log writes it; for tests.
std::string FormatEvent(Format format, absl::string_view message,
                        std::initializer_list<Field> fields);

}  // namespace mirage::logging

#endif  // MIRAGE_LOGGING_LOGGING_H_
