// Fuzzes the Hallucinate RPC's handler (server::HandleHallucinate, no transport): parse a
// mirage.v1.HallucinateRequest, validate and convert it, hallucinate. The limits are the
// server's kind but small (4 configurations, 4 samples, 1 MB answers), so that each input runs
// in milliseconds, and a 2 s deadline stands for the client's. Properties:
//  - every refusal has the code of a bad request (INVALID_ARGUMENT, RESOURCE_EXHAUSTED) or of
//    the deadline (CANCELLED);
//  - an answer reads back (proto_convert::FromHallucinateResponse) with its arrays matching its
//    layout, and every range is a number >= 0 (or +inf, no obstacle), min <= max;
//  - the answer is within the response budget;
//  - every request is answered within a bound of compute time (kMaxMs).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_check.h"
#include "mirage/v1/planner_service.pb.h"
#include "proto/convert/hallucinate_request.h"
#include "server/hallucinate_rpc.h"
#include "tests/support/sanitizers.h"

namespace {

namespace v1 = mirage::v1;

bool RangeOk(float r) { return !std::isnan(r) && r >= 0.0f; }

// The cost property (issue 14): every request, answered or refused, within a bound of compute
// time whatever its values - the work is bounded by the sizes (10000 poses, 4096 beams, and
// here 4 configurations of 4 samples), each configuration's plan by the plan window. The
// slowest found on the 2-core VM, 58 ms: 10000 commands spinning in place at 20 rad/s with dt
// 0.85 ms (its 8 s plan turns 160 rad, a pose kept every 0.1 rad), 4096 beams, 4 samples and
// the geometry; straight runs, arcs, zigzags, dt 1 ms to 1 s, poses or commands: under 31 ms.
// 250 ms leaves 4x for a busy CI. The sanitized build (clang -O1, ASan + UBSan) runs it about
// 48x slower: 2.8 s with the deadline lifted, cancelled at 2.1 s with it; 5 s leaves room and
// stays within libFuzzer's -timeout (10 s for this harness, fuzz/run_fuzzers.sh), so a slow
// input is reported as this property. Before, only that timeout bounded a request here.
constexpr double kMaxMs = mirage::testing::kSanitized ? 5000.0 : 250.0;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  v1::HallucinateRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  mirage::server::HallucinateLimits limits;
  limits.max_response_bytes = size_t{1} << 20;
  limits.max_configurations = 4;
  limits.max_samples = 4;
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::seconds(2);
  v1::HallucinateResponse response;
  const grpc::Status status = mirage::server::HandleHallucinate(
      request, mirage::hallucination::HallucinationConfig{}, limits,
      [&] { return std::chrono::steady_clock::now() > deadline; }, &response);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  FUZZ_LOG("hallucinate: code %d %s, %d configurations, %.2f ms",
           static_cast<int>(status.error_code()), status.error_message().c_str(),
           response.configurations_size(), ms);
  FUZZ_CHECK(ms <= kMaxMs, "the request took %.1f ms (code %d), over the %.0f ms bound", ms,
             static_cast<int>(status.error_code()), kMaxMs);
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
