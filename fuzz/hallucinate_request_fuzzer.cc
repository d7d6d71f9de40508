// Fuzzes the Hallucinate RPC's handler (server::HandleHallucinate, no transport): parse a
// mirage.v1.HallucinateRequest, validate and convert it, hallucinate. The limits are the
// server's kind but small (4 configurations, 4 samples, 1 MB answers), so that each input runs
// in milliseconds, and a 2 s deadline stands for the client's. Properties:
//  - every refusal has the code of a bad request (INVALID_ARGUMENT, RESOURCE_EXHAUSTED) or of
//    the deadline (CANCELLED);
//  - an answer reads back (proto_convert::FromHallucinateResponse) with its arrays matching its
//    layout, and every range is a number >= 0 (or +inf, no obstacle), min <= max;
//  - the answer is within the response budget.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_check.h"
#include "mirage/v1/planner_service.pb.h"
#include "proto/convert/hallucinate_request.h"
#include "server/hallucinate_rpc.h"

namespace {

namespace v1 = mirage::v1;

bool RangeOk(float r) { return !std::isnan(r) && r >= 0.0f; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  v1::HallucinateRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  mirage::server::HallucinateLimits limits;
  limits.max_response_bytes = size_t{1} << 20;
  limits.max_configurations = 4;
  limits.max_samples = 4;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  v1::HallucinateResponse response;
  const grpc::Status status = mirage::server::HandleHallucinate(
      request, mirage::hallucination::HallucinationConfig{}, limits,
      [&] { return std::chrono::steady_clock::now() > deadline; }, &response);
  FUZZ_LOG("hallucinate: code %d %s, %d configurations", static_cast<int>(status.error_code()),
           status.error_message().c_str(), response.configurations_size());
  if (!status.ok()) {
    const grpc::StatusCode c = status.error_code();
    FUZZ_CHECK(c == grpc::StatusCode::INVALID_ARGUMENT ||
                   c == grpc::StatusCode::RESOURCE_EXHAUSTED || c == grpc::StatusCode::CANCELLED,
               "code %d: %s", static_cast<int>(c), status.error_message().c_str());
    return 0;
  }
  FUZZ_CHECK(response.ByteSizeLong() <= limits.max_response_bytes, "answer of %zu bytes",
             response.ByteSizeLong());
  absl::StatusOr<mirage::proto_convert::HallucinateResult> result =
      mirage::proto_convert::FromHallucinateResponse(response);
  FUZZ_CHECK(result.ok(), "the answer does not read back: %s", result.status().ToString().c_str());
  const size_t beams = static_cast<size_t>(result->lidar.beams);
  FUZZ_CHECK(result->configurations.size() <= 4, "%zu configurations",
             result->configurations.size());
  for (const auto& c : result->configurations) {
    FUZZ_CHECK(c.scan.exits.exit.size() == beams, "%zu ranges for %zu beams",
               c.scan.exits.exit.size(), beams);
    for (size_t i = 0; i < beams; ++i) {
      FUZZ_CHECK(RangeOk(c.scan.exits.exit[i]), "range %zu is %g", i, c.scan.exits.exit[i]);
      if (!c.scan.max_range.empty()) {
        FUZZ_CHECK(RangeOk(c.scan.max_range[i]) && c.scan.exits.exit[i] <= c.scan.max_range[i],
                   "beam %zu: min %g, max %g", i, c.scan.exits.exit[i], c.scan.max_range[i]);
      }
    }
    for (float s : c.samples) FUZZ_CHECK(RangeOk(s), "sample range %g", s);
  }
  return 0;
}
