#ifndef MIRAGE_PROTO_CONVERT_PIPELINE_CONFIG_H_
#define MIRAGE_PROTO_CONVERT_PIPELINE_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/data/exploration.h"
#include "core/hallucination/hallucination_config.h"
#include "core/nn/trainer.h"

namespace mirage::proto_convert {

// The learning pipeline's settings as core structs. The robot and LiDAR sections of the file
// apply to both parts (exploration limits, hallucination footprint and layout).
struct PipelineSettings {
  data::ExplorationConfig exploration;
  hallucination::HallucinationConfig hallucination;
  nn::TrainConfig train;  // seed and threads come from the command line
};

// Parses text-proto (mirage.config.v1.PipelineConfig) over 'defaults': present fields replace
// defaults, absent ones keep them. Unknown fields and syntax errors are InvalidArgument with
// 'name', line and column; the result is validated (InvalidArgument with the reason).
absl::StatusOr<PipelineSettings> ParsePipelineConfig(absl::string_view text, absl::string_view name,
                                                     const PipelineSettings& defaults);

// Reads and parses a config file; an empty path gives the validated defaults.
absl::StatusOr<PipelineSettings> LoadPipelineConfig(const std::string& path,
                                                    const PipelineSettings& defaults);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_PIPELINE_CONFIG_H_
