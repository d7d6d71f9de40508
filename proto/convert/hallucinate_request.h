#ifndef MIRAGE_PROTO_CONVERT_HALLUCINATE_REQUEST_H_
#define MIRAGE_PROTO_CONVERT_HALLUCINATE_REQUEST_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/data/recorded_run.h"
#include "core/hallucination/hallucination_config.h"
#include "core/hallucination/trajectory_hallucination.h"
#include "mirage/v1/planner_service.pb.h"

namespace mirage::proto_convert {

// Fixed limits of a Hallucinate request (planner_service.proto documents them for clients).
inline constexpr int kMaxTrajectoryPoses = 10000;        // poses, or commands
inline constexpr double kMinTrajectoryDt = 1e-4;         // s
inline constexpr double kMaxTrajectoryDt = 10.0;         // s
inline constexpr double kMaxTrajectoryCoordinate = 1e6;  // m, |x| and |y| of a pose
inline constexpr double kMaxTrajectorySpeed = 20.0;      // |v| m/s and |w| rad/s; pose steps / dt
inline constexpr int kMaxHallucinateBeams = 4096;
inline constexpr double kMaxHallucinateRange = 100.0;  // m, lidar.range_max

// What a server accepts (its config may change them): the response budget, which is its max
// message size, and the most configurations and samples a request may ask for (a request's
// max_configurations of 0 asks for max_configurations).
struct HallucinateLimits {
  size_t max_response_bytes = size_t{4} << 20;
  int max_configurations = 512;
  int max_samples = 64;
};

// A validated Hallucinate request in core terms.
struct HallucinateQuery {
  hallucination::HallucinationConfig config;  // the request's technique and LiDAR layout
  data::RecordedRun trajectory;               // record k at t = k * dt
  std::vector<size_t> configurations;         // record indices of the c_t to hallucinate at
  int samples = 0;
  uint64_t seed = 0;
  bool include_geometry = false;
};

// Validates 'request' and converts it over 'defaults' (the server's hallucination settings:
// footprint, plan horizon, minimal set and sampler, and the LiDAR when the request has none).
// InvalidArgument naming the field for: no technique, no trajectory or both poses and
// commands, more than kMaxTrajectoryPoses, non-finite or out-of-range values, dt outside
// [kMinTrajectoryDt, kMaxTrajectoryDt], a trajectory shorter than one plan horizon, samples
// outside [0, limits.max_samples] or with the most constrained technique, max_configurations
// outside [0, limits.max_configurations], and a bad LiDAR layout. ResourceExhausted when the
// response would exceed limits.max_response_bytes, saying what to ask for instead.
absl::StatusOr<HallucinateQuery> ToHallucinateQuery(
    const v1::HallucinateRequest& request, const hallucination::HallucinationConfig& defaults,
    const HallucinateLimits& limits);

// An upper bound on the encoded size of the response to 'query' without its geometry (plans
// and obstacles add a size known only once they are built).
size_t EstimateHallucinateResponseBytes(const HallucinateQuery& query);

// The response's layout and footprint fields for the settings it is computed with.
void ToHallucinateResponseHeader(const hallucination::HallucinationConfig& config,
                                 v1::HallucinateResponse* response);

// One configuration of the response; the plan and the minimal set only with 'geometry'.
void ToHallucinatedConfiguration(const hallucination::ConfigurationHallucination& c, bool geometry,
                                 v1::HallucinatedConfiguration* out);

// A response in core terms (clients): the layout, the footprint (padding folded into its
// size) and each configuration, with its plan and minimal set when the response has geometry
// (the swept footprint is left empty: it follows from the plan and footprint).
struct HallucinateResult {
  geometry::LidarSpec lidar;
  geometry::Footprint footprint;
  std::vector<hallucination::ConfigurationHallucination> configurations;
};

// InvalidArgument when the layout is unusable or a configuration's arrays do not match it.
absl::StatusOr<HallucinateResult> FromHallucinateResponse(const v1::HallucinateResponse& response);

}  // namespace mirage::proto_convert

#endif  // MIRAGE_PROTO_CONVERT_HALLUCINATE_REQUEST_H_
