// Fuzzes the config file parsers (text-format protobuf over the defaults, then validation).
// The first byte picks the schema: server, bridge, pipeline, planner or navigation config; the
// rest is the file's text. Properties: a refusal is INVALID_ARGUMENT and names the file; what
// parses is valid by the settings' own Validate().
#include <cstdint>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/string_view.h"
#include "fuzz/fuzz_check.h"
#include "proto/convert/pipeline_config.h"
#include "proto/convert/planner_config.h"
#include "robot_bridge/bridge_config.h"
#include "server/server_config.h"

namespace {

constexpr absl::string_view kName = "fuzz.textproto";

template <typename T>
bool Refused(const absl::StatusOr<T>& parsed) {
  if (parsed.ok()) return false;
  FUZZ_CHECK(parsed.status().code() == absl::StatusCode::kInvalidArgument, "%s",
             parsed.status().ToString().c_str());
  FUZZ_CHECK(absl::StrContains(parsed.status().message(), kName), "the error names no file: %s",
             parsed.status().ToString().c_str());
  return true;
}

void CheckValid(const absl::Status& s, const char* what) {
  FUZZ_CHECK(s.ok(), "a parsed %s config is invalid: %s", what, s.ToString().c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const absl::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 5) {
    case 0: {
      auto s = mirage::server::ParseServerConfig(text, kName);
      if (!Refused(s)) CheckValid(s->Validate(), "server");
      break;
    }
    case 1: {
      auto s = mirage::robot_bridge::ParseBridgeConfig(text, kName);
      if (!Refused(s)) CheckValid(s->Validate(), "bridge");
      break;
    }
    case 2: {
      auto s = mirage::proto_convert::ParsePipelineConfig(text, kName, {});
      if (!Refused(s)) {
        CheckValid(s->exploration.Validate(), "pipeline exploration");
        CheckValid(s->hallucination.Validate(), "pipeline hallucination");
      }
      break;
    }
    case 3: {
      auto s = mirage::proto_convert::ParsePlannerConfig(text, kName, {});
      if (!Refused(s)) {
        CheckValid(s->hlsd.Validate(), "planner hlsd");
        CheckValid(s->dwa.Validate(), "planner dwa");
      }
      break;
    }
    default: {
      auto s = mirage::proto_convert::ParseNavigationConfig(text, kName, {});
      if (!Refused(s)) CheckValid(s->Validate(), "navigation");
      break;
    }
  }
  return 0;
}
