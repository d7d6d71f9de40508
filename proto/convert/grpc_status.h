#ifndef MIRAGE_PROTO_CONVERT_GRPC_STATUS_H_
#define MIRAGE_PROTO_CONVERT_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace mirage::proto_convert {

// The one mapping between core statuses and gRPC's, both ways: the same code (the two
// enumerations agree), the same message.
grpc::Status ToGrpcStatus(const absl::Status& status);
// A gRPC status as a core one; a non-empty 'context' (the server's address, say) prefixes the
// message as "context: message".
absl::Status FromGrpcStatus(const grpc::Status& status, absl::string_view context = "");

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_GRPC_STATUS_H_
