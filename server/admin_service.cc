#include "server/admin_service.h"

#include "proto/convert/grpc_status.h"
#include "proto/convert/plan_request.h"

namespace mirage::server {

grpc::Status AdminService::ReloadModels(grpc::ServerContext*, const v1::ReloadModelsRequest*,
                                        v1::ReloadModelsResponse* response) {
  absl::StatusOr<ModelReloader::Result> result = reloader_->Reload();
  if (!result.ok()) return proto_convert::ToGrpcStatus(result.status());
  for (const auto& [name, planner] : result->registry->planners()) {
    v1::Policy* p = response->add_policies();
    proto_convert::ToPolicy(planner->info(), p);
    p->set_name(name);
  }
  response->set_load_seconds(result->load_seconds);
  response->set_generation(result->generation);
  return grpc::Status::OK;
}

}  // namespace mirage::server
