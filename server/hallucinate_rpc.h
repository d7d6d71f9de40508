#ifndef MIRAGE_SERVER_HALLUCINATE_RPC_H_
#define MIRAGE_SERVER_HALLUCINATE_RPC_H_

#include <grpcpp/support/status.h>

#include <functional>

#include "core/hallucination/hallucination_config.h"
#include "mirage/v1/planner_service.pb.h"
#include "proto/convert/hallucinate_request.h"

namespace mirage::server {

// Limits of the Hallucinate RPC: max_response_bytes is the largest response the server may send
// (its max message size; a request whose answer would be larger is refused with
// RESOURCE_EXHAUSTED instead of failing in the transport), max_configurations and max_samples
// the most a request may ask for.
using HallucinateLimits = proto_convert::HallucinateLimits;

// mirage.v1.Planner/Hallucinate: validates and converts 'request' over 'defaults' (footprint,
// plan horizon, minimal set, sampler, and the LiDAR when the request has none), then
// hallucinates configuration after configuration into 'response'. Between configurations it
// polls 'cancelled' (CANCELLED once it returns true: the caller went away or its deadline
// passed) and the size the response has grown to (RESOURCE_EXHAUSTED past the limit, which
// only geometry can reach after the up-front estimate). INVALID_ARGUMENT for a bad request.
grpc::Status HandleHallucinate(const v1::HallucinateRequest& request,
                               const hallucination::HallucinationConfig& defaults,
                               const HallucinateLimits& limits,
                               const std::function<bool()>& cancelled,
                               v1::HallucinateResponse* response);

}  // namespace mirage::server

#endif  // MIRAGE_SERVER_HALLUCINATE_RPC_H_
