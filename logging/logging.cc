#include "logging/logging.h"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/json_string.h"

namespace mirage::logging {
namespace {

std::atomic<Format> g_format{Format::kText};

// Text values with spaces, quotes or '=' are quoted (logfmt), others bare.
std::string TextValue(const std::string& v) {
  if (!v.empty() && v.find_first_of(" \"=\n\t") == std::string::npos) return v;
  return absl::StrCat("\"", common::JsonEscape(v), "\"");
}

spdlog::level::level_enum ToSpd(Level level) {
  switch (level) {
    case Level::kTrace:
      return spdlog::level::trace;
    case Level::kDebug:
      return spdlog::level::debug;
    case Level::kInfo:
      return spdlog::level::info;
    case Level::kWarn:
      return spdlog::level::warn;
    case Level::kError:
      return spdlog::level::err;
    case Level::kOff:
      break;
  }
  return spdlog::level::off;
}

}  // namespace

Field::Field(absl::string_view key, absl::string_view value) : key_(key), value_(value) {}
Field::Field(absl::string_view key, int64_t value)
    : key_(key), value_(absl::StrCat(value)), quoted_(false) {}
Field::Field(absl::string_view key, uint64_t value)
    : key_(key), value_(absl::StrCat(value)), quoted_(false) {}
Field::Field(absl::string_view key, double value)
    : key_(key),
      value_(std::isfinite(value) ? absl::StrFormat("%.6g", value) : "null"),
      quoted_(false) {}
Field::Field(absl::string_view key, bool value)
    : key_(key), value_(value ? "true" : "false"), quoted_(false) {}

std::string FormatEvent(Format format, absl::string_view message,
                        std::initializer_list<Field> fields) {
  std::string out;
  if (format == Format::kJson) {
    absl::StrAppend(&out, "\"msg\":\"", common::JsonEscape(message), "\"");
    for (const Field& f : fields) {
      absl::StrAppend(&out, ",\"", common::JsonEscape(f.key()), "\":");
      if (f.quoted()) {
        absl::StrAppend(&out, "\"", common::JsonEscape(f.value()), "\"");
      } else {
        absl::StrAppend(&out, f.value());
      }
    }
    return out;
  }
  out = std::string(message);
  for (const Field& f : fields) absl::StrAppend(&out, " ", f.key(), "=", TextValue(f.value()));
  return out;
}

bool IsLevelName(absl::string_view level) {
  for (const char* l : {"trace", "debug", "info", "warn", "error", "off"}) {
    if (level == l) return true;
  }
  return false;
}

absl::Status Setup(absl::string_view level, Format format) {
  const std::string l(level);
  const spdlog::level::level_enum spd = spdlog::level::from_str(l);
  if (!IsLevelName(level)) {
    return absl::InvalidArgumentError(
        absl::StrCat("log level '", level, "' is not one of trace, debug, info, warn, error, off"));
  }
  auto logger =
      std::make_shared<spdlog::logger>("mirage", std::make_shared<spdlog::sinks::stderr_sink_mt>());
  logger->set_level(spd);
  logger->flush_on(spdlog::level::trace);
  logger->set_pattern(format == Format::kJson
                          ? "{\"ts\":\"%Y-%m-%dT%H:%M:%S.%eZ\",\"level\":\"%l\",%v}"
                          : "%Y-%m-%dT%H:%M:%S.%eZ %-5l %v",
                      spdlog::pattern_time_type::utc);
  spdlog::set_default_logger(std::move(logger));
  g_format.store(format);
  return absl::OkStatus();
}

bool Enabled(Level level) { return spdlog::default_logger_raw()->should_log(ToSpd(level)); }

void Log(Level level, absl::string_view message, std::initializer_list<Field> fields) {
  spdlog::logger* logger = spdlog::default_logger_raw();
  const spdlog::level::level_enum spd = ToSpd(level);
  if (!logger->should_log(spd)) return;
  const std::string line = FormatEvent(g_format.load(), message, fields);
  logger->log(spd, spdlog::string_view_t(line.data(), line.size()));
}

}  // namespace mirage::logging
