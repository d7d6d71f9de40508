#include "server/hallucinate_rpc.h"

#include "absl/strings/str_format.h"
#include "proto/convert/grpc_status.h"
#include "proto/convert/hallucinate_request.h"

namespace mirage::server {

grpc::Status HandleHallucinate(const v1::HallucinateRequest& request,
                               const hallucination::HallucinationConfig& defaults,
                               const HallucinateLimits& limits,
                               const std::function<bool()>& cancelled,
                               v1::HallucinateResponse* response) {
  response->Clear();
  absl::StatusOr<proto_convert::HallucinateQuery> query =
      proto_convert::ToHallucinateQuery(request, defaults, limits);
  if (!query.ok()) return proto_convert::ToGrpcStatus(query.status());
  proto_convert::ToHallucinateResponseHeader(query->config, response);
  response->mutable_configurations()->Reserve(static_cast<int>(query->configurations.size()));
  size_t bytes = response->ByteSizeLong();
  const size_t total = query->configurations.size();
  const absl::Status s = hallucination::HallucinateConfigurations(
      query->trajectory, query->configurations, query->config, query->samples, query->seed,
      [&](const hallucination::ConfigurationHallucination& c) {
        if (cancelled && cancelled()) {
          return absl::CancelledError(
              "Hallucinate cancelled: the caller went away or its "
              "deadline passed");
        }
        v1::HallucinatedConfiguration* out = response->add_configurations();
        proto_convert::ToHallucinatedConfiguration(c, query->include_geometry, out);
        bytes += 1 + 5 + out->ByteSizeLong();  // tag, length, message
        if (bytes > limits.max_response_bytes) {
          return absl::ResourceExhaustedError(absl::StrFormat(
              "the response passed the server's message limit of %d bytes at configuration %d "
              "of %d: ask for fewer configurations (max_configurations) or samples, or no "
              "geometry (include_geometry)",
              limits.max_response_bytes, response->configurations_size(), total));
        }
        return absl::OkStatus();
      });
  if (!s.ok()) {
    response->Clear();
    return proto_convert::ToGrpcStatus(s);
  }
  return grpc::Status::OK;
}

}  // namespace mirage::server
