// The canonical status-code names (absl's, which gRPC's agree with) and the gRPC mapping.
#include "core/common/status_codes.h"

#include <gtest/gtest.h>

#include "proto/convert/grpc_status.h"

namespace mirage::common {
namespace {

TEST(StatusCodeNameTest, CanonicalNames) {
  EXPECT_EQ(StatusCodeName(0), "OK");
  EXPECT_EQ(StatusCodeName(5), "NOT_FOUND");
  EXPECT_EQ(StatusCodeName(8), "RESOURCE_EXHAUSTED");
  EXPECT_EQ(StatusCodeName(12), "UNIMPLEMENTED");
  EXPECT_EQ(StatusCodeName(16), "UNAUTHENTICATED");
  EXPECT_EQ(StatusCodeName(17), "UNKNOWN");
  EXPECT_EQ(StatusCodeName(-1), "UNKNOWN");
}

TEST(GrpcStatusTest, BothWaysKeepTheCodeAndTheMessage) {
  for (int c = 0; c < kStatusCodeCount; ++c) {
    const absl::Status core(static_cast<absl::StatusCode>(c), c == 0 ? "" : "why");
    const grpc::Status wire = proto_convert::ToGrpcStatus(core);
    EXPECT_EQ(static_cast<int>(wire.error_code()), c);
    EXPECT_EQ(wire.error_message(), c == 0 ? "" : "why");
    const absl::Status back = proto_convert::FromGrpcStatus(wire);
    EXPECT_EQ(back, core) << StatusCodeName(c);
    if (c != 0) {
      EXPECT_EQ(proto_convert::FromGrpcStatus(wire, "host:1").message(), "host:1: why");
    }
  }
}

}  // namespace
}  // namespace mirage::common
