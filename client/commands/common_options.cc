#include "client/commands/common_options.h"

#include <cstdio>

#include "absl/strings/str_cat.h"

namespace mirage::client {

absl::StatusOr<proto_convert::PipelineSettings> LoadSettings(const std::string& dataset,
                                                             const std::string& config_path) {
  proto_convert::PipelineSettings defaults;
  absl::StatusOr<data::ExplorationConfig> preset =
      data::ExplorationPreset(dataset.empty() ? "d0.4" : dataset);
  if (!preset.ok()) return preset.status();
  defaults.exploration = *preset;
  return proto_convert::LoadPipelineConfig(config_path, defaults);
}

absl::StatusOr<data::Technique> ParseTechnique(const std::string& name) {
  if (name == "most-constrained" || name == "lfh") return data::Technique::kMostConstrained;
  if (name == "minimal" || name == "hlsd") return data::Technique::kMinimal;
  return absl::InvalidArgumentError(absl::StrCat(
      "unknown technique '", name, "': expected most-constrained (lfh) or minimal (hlsd)"));
}

int ReportError(const std::string& command, const absl::Status& status) {
  return ReportError(command, status, status.code() == absl::StatusCode::kInvalidArgument ? 2 : 1);
}

int ReportError(const std::string& command, const absl::Status& status, int exit_code) {
  std::fprintf(stderr, "mirage %s: %s\n", command.c_str(), std::string(status.message()).c_str());
  return exit_code;
}

}  // namespace mirage::client
