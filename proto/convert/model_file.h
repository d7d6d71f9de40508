#ifndef MIRAGE_PROTO_CONVERT_MODEL_FILE_H_
#define MIRAGE_PROTO_CONVERT_MODEL_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/nn/model.h"

namespace mirage::proto_convert {

// Model files: a Mirage container of kind kModel whose payload is a serialized
// mirage.model.v1.Model. Written atomically; InvalidArgument for a model that fails
// Model::Validate.
absl::Status WriteModelFile(const std::string& path, const nn::Model& model);

// Reads and checks a model file: container checks, then the message (format version, layer
// shapes against the encoding, weight counts, finite values, normalisation). Errors name the
// file and the problem.
absl::StatusOr<nn::Model> ReadModelFile(const std::string& path);

// The payload conversion alone (tests and fuzzing).
std::string EncodeModelPayload(const nn::Model& model);
absl::StatusOr<nn::Model> DecodeModelPayload(absl::string_view name, absl::string_view payload);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_MODEL_FILE_H_
