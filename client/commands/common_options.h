#ifndef MIRAGE_CLIENT_COMMANDS_COMMON_OPTIONS_H_
#define MIRAGE_CLIENT_COMMANDS_COMMON_OPTIONS_H_

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/data/sample_set.h"
#include "proto/convert/pipeline_config.h"

namespace mirage::client {

// Loads the pipeline settings: the data set preset 'dataset' ("d0.4" or "d1.0", or empty for
// d0.4) under the config file 'config_path' (optional).
absl::StatusOr<proto_convert::PipelineSettings> LoadSettings(const std::string& dataset,
                                                             const std::string& config_path);

// "most-constrained" / "lfh" or "minimal" / "hlsd".
absl::StatusOr<data::Technique> ParseTechnique(const std::string& name);

// Prints "mirage <command>: <message>" to stderr and returns the exit code for 'status'
// (1, or 2 for InvalidArgument).
int ReportError(const std::string& command, const absl::Status& status);

// Prints "mirage <command>: <message>" to stderr and returns 'exit_code', for the commands whose
// exit code depends on where the error came from rather than on its status code.
int ReportError(const std::string& command, const absl::Status& status, int exit_code);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_COMMON_OPTIONS_H_
